#include "stewart/sim/cvode/fixed_size_vector.h"

#include <cmath>

namespace stewart::cvode {

void UseFixedSizeVectorOps(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = [](sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
    Entries(z) = a * Entries(x) + b * Entries(y);
  };
  ops->nvconst = [](sunrealtype c, N_Vector z) { Entries(z).setConstant(c); };
  ops->nvprod = [](N_Vector x, N_Vector y, N_Vector z) {
    Entries(z) = Entries(x).cwiseProduct(Entries(y));
  };
  ops->nvdiv = [](N_Vector x, N_Vector y, N_Vector z) {
    Entries(z) = Entries(x).cwiseQuotient(Entries(y));
  };
  ops->nvscale = [](sunrealtype c, N_Vector x, N_Vector z) { Entries(z) = c * Entries(x); };
  ops->nvabs = [](N_Vector x, N_Vector z) { Entries(z) = Entries(x).cwiseAbs(); };
  ops->nvinv = [](N_Vector x, N_Vector z) { Entries(z) = Entries(x).cwiseInverse(); };
  ops->nvaddconst = [](N_Vector x, sunrealtype b, N_Vector z) {
    Entries(z) = Entries(x).array() + b;
  };
  ops->nvmaxnorm = [](N_Vector x) { return Entries(x).cwiseAbs().maxCoeff(); };
  ops->nvmin = [](N_Vector x) { return Entries(x).minCoeff(); };
  ops->nvwrmsnorm = [](N_Vector x, N_Vector w) {
    return std::sqrt(Entries(x).cwiseProduct(Entries(w)).squaredNorm() / state::kPlantSize);
  };
  // The fused operations, in the order of SUNDIALS' fallbacks (a loop of
  // N_VScale / N_VLinearSum), so that they round alike.
  ops->nvlinearcombination = [](int n, sunrealtype* c, N_Vector* x, N_Vector z) {
    Vector12d sum = c[0] * Entries(x[0]);
    for (int i = 1; i < n; ++i) sum += c[i] * Entries(x[i]);
    Entries(z) = sum;
    return 0;
  };
  ops->nvscaleaddmulti = [](int n, sunrealtype* a, N_Vector x, N_Vector* y, N_Vector* z) {
    const Vector12d xv = Entries(x);
    for (int i = 0; i < n; ++i) Entries(z[i]) = a[i] * xv + Entries(y[i]);
    return 0;
  };
}

}  // namespace stewart::cvode
