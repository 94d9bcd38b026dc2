// TraceFile's objects besides the runs: /summary, matrices, scalars,
// strings, attributes and copies from other files.
#include "stewart/io/trace_file.h"

#include "stewart/io/hdf5_objects.h"
#include "stewart/io/message_text.h"
#include "stewart/io/summary_layout.h"
#include "stewart/io/trace_file_impl.h"

namespace stewart {

using namespace io_detail;

namespace {

// Runs `create` on `impl`'s file, under the lock, once the new object
// `object` (normalised) is known to be free, with its parent groups created.
template <typename F>
void CreateObject(TraceFile::Impl& impl, const std::string& object, F&& create) {
  GuardedWrite(impl, "cannot write " + Quote(object) + " to " + impl.Describe(), [&] {
    impl.RequireWritable("write " + Quote(object));
    RequireFreePath(*impl.file, object, "cannot write " + Quote(object), impl.Describe());
    CreateGroups(*impl.file, object, /*itself=*/false);
    create(*impl.file);
  });
}

// A rows×cols dataset of `file_type` at `path` holding `m` (WriteMatrix,
// WriteIntegerMatrix), with `units` and, when not empty, `columns`.
template <typename T>
void WriteMatrixDataset(TraceFile::Impl& impl, const std::string& path,
                        const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& m,
                        const H5::PredType& file_type, const H5::PredType& memory_type,
                        const std::string& units, const std::string& columns) {
  // Small matrices (gains, tables) live in the object header.
  constexpr std::size_t kCompactBytes = 16384;
  const std::string object = NormalizeObjectPath(path, "dataset path");
  const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major = m;
  CreateObject(impl, object, [&](H5::H5File& file) {
    const hsize_t dims[2] = {static_cast<hsize_t>(m.rows()), static_cast<hsize_t>(m.cols())};
    H5::DSetCreatPropList dcpl;
    if (static_cast<std::size_t>(m.size()) * sizeof(T) <= kCompactBytes)
      dcpl.setLayout(H5D_COMPACT);
    H5::DataSet dataset = file.createDataSet(object, file_type, H5::DataSpace(2, dims), dcpl,
                                             H5::DSetAccPropList::DEFAULT, IntermediateGroups());
    if (m.size() > 0) dataset.write(row_major.data(), memory_type);
    SetStringAttribute(dataset, "units", units);
    if (!columns.empty()) SetStringAttribute(dataset, "columns", columns);
  });
}

// Runs `set` on the object at `object` of `impl`'s file (for the attribute
// writers).
template <typename F>
void SetAttributeOf(TraceFile::Impl& impl, const std::string& object, const std::string& name,
                    F&& set) {
  const std::string abs =
      Absolute(object) == "/" ? "/" : NormalizeObjectPath(object, "object path");
  const std::string describe = Quote(abs) + " of " + impl.Describe();
  GuardedWrite(impl, "cannot write attribute " + Quote(name) + " of " + describe, [&] {
    impl.RequireWritable("write attribute " + Quote(name));
    WithObjectAt(*impl.file, abs, describe, [&](H5::H5Object& o) { set(o); });
  });
}

}  // namespace

void TraceFile::WriteSummary(const SummaryTable& table) {
  const SummaryLayout layout = LayoutOf(table);
  const std::vector<char> packed = PackRows(table, layout);
  GuardedWrite(*impl_, "cannot write /summary of " + impl_->Describe(), [&] {
    impl_->RequireWritable("write /summary");
    RequireFreePath(*impl_->file, "/summary", "cannot write /summary", impl_->Describe());
    WriteSummaryDataset(*impl_->file, "/summary", layout, packed, table.rows(), table.units);
  });
}

void TraceFile::WriteMatrix(const std::string& path, const Eigen::MatrixXd& m,
                            const std::string& units, const std::string& columns) {
  WriteMatrixDataset<double>(*impl_, path, m, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE,
                             units, columns);
}

void TraceFile::WriteIntegerMatrix(
    const std::string& path, const Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic>& m,
    const std::string& units, const std::string& columns) {
  WriteMatrixDataset<std::int64_t>(*impl_, path, m, H5::PredType::STD_I64LE,
                                   H5::PredType::NATIVE_INT64, units, columns);
}

void TraceFile::WriteScalar(const std::string& path, double value, const std::string& units) {
  const std::string object = NormalizeObjectPath(path, "dataset path");
  CreateObject(*impl_, object, [&](H5::H5File& file) {
    WriteScalarAt(file, object, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE, &value,
                  units);
  });
}

void TraceFile::WriteInteger(const std::string& path, std::int64_t value,
                             const std::string& units) {
  const std::string object = NormalizeObjectPath(path, "dataset path");
  CreateObject(*impl_, object, [&](H5::H5File& file) {
    WriteScalarAt(file, object, H5::PredType::STD_I64LE, H5::PredType::NATIVE_INT64, &value, units);
  });
}

void TraceFile::WriteString(const std::string& path, const std::string& text) {
  const std::string object = NormalizeObjectPath(path, "dataset path");
  CreateObject(*impl_, object, [&](H5::H5File& file) {
    const H5::StrType type = VariableString();
    H5::DataSet dataset =
        file.createDataSet(object, type, H5::DataSpace(H5S_SCALAR), H5::DSetCreatPropList::DEFAULT,
                           H5::DSetAccPropList::DEFAULT, IntermediateGroups());
    dataset.write(text, type);
  });
}

void TraceFile::WriteStringAttribute(const std::string& object, const std::string& name,
                                     const std::string& value) {
  SetAttributeOf(*impl_, object, name,
                 [&](H5::H5Object& o) { SetStringAttribute(o, name, value); });
}

void TraceFile::WriteIntegerAttribute(const std::string& object, const std::string& name,
                                      std::int64_t value) {
  SetAttributeOf(*impl_, object, name, [&](H5::H5Object& o) {
    SetScalarAttribute<std::int64_t>(o, name, H5::PredType::STD_I64LE, H5::PredType::NATIVE_INT64,
                                     value);
  });
}

void TraceFile::CopyFrom(const std::string& source_file, const std::string& source_object,
                         const std::string& target_object) {
  const std::string source = NormalizeObjectPath(source_object, "source object");
  const std::string target = NormalizeObjectPath(target_object, "target object");
  const std::string what = "cannot copy " + Quote(source) + " of " + Quote(source_file) + " to " +
                           Quote(target) + " of " + impl_->Describe();
  GuardedWrite(*impl_, what, [&] {
    impl_->RequireWritable("copy " + Quote(source));
    RequireFreePath(*impl_->file, target, "cannot copy to " + Quote(target), impl_->Describe());
    H5::H5File input(source_file, H5F_ACC_RDONLY);
    if (!ObjectExists(input, source)) throw OutputError(what + ": no such object");
    CreateGroups(*impl_->file, target, /*itself=*/false);
    const H5::LinkCreatPropList lcpl = IntermediateGroups();
    if (H5Ocopy(input.getId(), source.c_str(), impl_->file->getId(), target.c_str(), H5P_DEFAULT,
                lcpl.getId()) < 0) {
      const std::string message = OneLine(what) + ": " + Hdf5Error("H5Ocopy failed");
      impl_->CheckHealth();
      throw OutputError(message);
    }
  });
}

}  // namespace stewart
