#include "stewart/io/trace_columns.h"

#include <limits>

namespace stewart::io_detail {
namespace {

template <typename V>
void Put(const V& v, double* row) {
  for (Eigen::Index i = 0; i < v.size(); ++i) row[i] = v(i);
}

}  // namespace

constexpr ColumnSpec kColumns[kNumColumns] = {
    {"t", 1, true, "s", "t", false, [](const Sample& s, double* r) { *r = s.t; }},
    {"q", 6, false, "m, m, m, rad, rad, rad", "x, y, z, θx, θy, θz", false,
     [](const Sample& s, double* r) { Put(s.chi.segment<6>(state::kPose), r); }},
    {"qdot", 6, false, "m/s, m/s, m/s, rad/s, rad/s, rad/s", "ẋ, ẏ, ż, ωx, ωy, ωz", false,
     [](const Sample& s, double* r) { Put(s.chi.segment<6>(state::kTwist), r); }},
    {"x_hat", 18, false,
     "m, m, m, rad, rad, rad, m/s, m/s, m/s, rad/s, rad/s, rad/s, N, N, N, m, m, m",
     "x, y, z, θx, θy, θz, ẋ, ẏ, ż, ωx, ωy, ωz, fx, fy, fz, rx, ry, rz", false,
     [](const Sample& s, double* r) { Put(s.x_hat, r); }},
    {"P_diag", 18, false,
     "m^2, m^2, m^2, rad^2, rad^2, rad^2, (m/s)^2, (m/s)^2, (m/s)^2, "
     "(rad/s)^2, (rad/s)^2, (rad/s)^2, N^2, N^2, N^2, m^2, m^2, m^2",
     "x, y, z, θx, θy, θz, ẋ, ẏ, ż, ωx, ωy, ωz, fx, fy, fz, rx, ry, rz", false,
     [](const Sample& s, double* r) { Put(s.P.diagonal(), r); }},
    {"y", 9, false, "m", "l1, l2, l3, l4, l5, l6, rx, ry, rz", false,
     [](const Sample& s, double* r) { Put(s.y, r); }},
    {"u", 6, false, "N", "u1, u2, u3, u4, u5, u6", false,
     [](const Sample& s, double* r) { Put(s.u, r); }},
    {"u_ff", 6, false, "N", "u1, u2, u3, u4, u5, u6", false,
     [](const Sample& s, double* r) { Put(s.u_ff, r); }},
    {"f", 3, false, "N", "fx, fy, fz", false, [](const Sample& s, double* r) { Put(s.f, r); }},
    {"r", 3, false, "m", "rx, ry, rz", false, [](const Sample& s, double* r) { Put(s.r, r); }},
    {"nis", 1, true, "1", "nis", false, [](const Sample& s, double* r) { *r = s.nis; }},
    {"q_ref", 6, false, "m, m, m, rad, rad, rad", "x, y, z, θx, θy, θz", false,
     [](const Sample& s, double* r) { Put(s.q_ref, r); }},
    {"nees", 1, true, "1", "nees", false, [](const Sample& s, double* r) { *r = s.nees; }},
    {"mode_probability", 2, false, "1", "no_force, force", true,
     [](const Sample& s, double* r) { Put(s.mode_probability, r); }},
    {"bias_hat", 3, false, "N", "bx, by, bz", true,
     [](const Sample& s, double* r) {
       if (s.bias_estimated) {
         Put(s.bias, r);
       } else {
         r[0] = r[1] = r[2] = std::numeric_limits<double>::quiet_NaN();
       }
     }},
};
static_assert(kColumns[kNumColumns - 1].name != nullptr, "kNumColumns counts kColumns");

}  // namespace stewart::io_detail
