#include "stewart/io/trace_reader.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <initializer_list>

#include "stewart/io/hdf5_error.h"
#include "stewart/io/hdf5_objects.h"
#include "stewart/io/message_text.h"
#include "stewart/io/object_path.h"
#include "stewart/io/output_path.h"
#include "stewart/io/summary_layout.h"

namespace stewart {

using namespace io_detail;

namespace {

bool OneOf(H5T_class_t c, std::initializer_list<H5T_class_t> classes) {
  return std::find(classes.begin(), classes.end(), c) != classes.end();
}

// The creation-order flags of group `g` (H5P_CRT_ORDER_*; 0 when unknown).
unsigned CreationOrderFlags(const H5::Group& g) {
  const hid_t id = H5Gget_create_plist(g.getId());
  if (id < 0) return 0;
  const Hdf5Handle gcpl(id, &H5Pclose, "cannot read a group-creation property list");
  unsigned flags = 0;
  if (H5Pget_link_creation_order(gcpl.id(), &flags) < 0) return 0;
  return flags;
}

// The name of the `i`-th link of `g` in creation order.
std::string LinkNameByCreationOrder(const H5::Group& g, hsize_t i, const std::string& describe) {
  const ssize_t size = H5Lget_name_by_idx(g.getId(), ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, i,
                                          nullptr, 0, H5P_DEFAULT);
  std::vector<char> name(size > 0 ? static_cast<std::size_t>(size) + 1 : 1, '\0');
  if (size < 0 || H5Lget_name_by_idx(g.getId(), ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, i,
                                     name.data(), name.size(), H5P_DEFAULT) < 0) {
    throw H5::GroupIException("H5Lget_name_by_idx", "cannot list " + describe);
  }
  return name.data();
}

}  // namespace

struct TraceReader::Impl {
  std::string path;
  std::unique_ptr<H5::H5File> file;

  std::string Describe(const std::string& object) const {
    return Quote(Absolute(object)) + " of " + Quote(path);
  }
  // Calls f(H5::H5Object&) on the group or dataset at `object`.
  template <typename F>
  void WithObject(const std::string& object, F&& f) const {
    WithObjectAt(*file, Absolute(object), Describe(object), std::forward<F>(f));
  }
  H5::DataSet OpenDataSet(const std::string& object) const {
    const std::string abs = Absolute(object);
    if (!ObjectExists(*file, abs)) throw OutputError("no dataset " + Describe(object));
    if (file->childObjType(abs) != H5O_TYPE_DATASET) {
      throw OutputError(Describe(object) + " is not a dataset");
    }
    return file->openDataSet(abs);
  }
  // The one-element dataset `object` of one of the type classes `classes`;
  // throws OutputError("... is not <kind>") for another.
  H5::DataSet OpenScalar(const std::string& object, std::initializer_list<H5T_class_t> classes,
                         const char* kind) const {
    H5::DataSet d = OpenDataSet(object);
    if (!OneOf(d.getTypeClass(), classes) || d.getSpace().getSimpleExtentNpoints() != 1) {
      throw OutputError(Describe(object) + " is not " + kind);
    }
    return d;
  }
  // Reads, with read(attribute, &value), the attribute `name` of `object`:
  // of one of the type classes `classes` and, if `scalar`, one element;
  // throws OutputError("... is not <kind>") otherwise.
  template <typename T, typename F>
  T ReadAttribute(const std::string& object, const std::string& name,
                  std::initializer_list<H5T_class_t> classes, bool scalar, const char* kind,
                  F&& read) const {
    const std::string describe = "attribute " + Quote(name) + " of " + Describe(object);
    return Guarded("cannot read " + describe, [&] {
      T value{};
      WithObject(object, [&](H5::H5Object& o) {
        if (!o.attrExists(name)) {
          throw OutputError("no attribute " + Quote(name) + " on " + Describe(object));
        }
        H5::Attribute a = o.openAttribute(name);
        if (!OneOf(a.getTypeClass(), classes) ||
            (scalar && a.getSpace().getSimpleExtentNpoints() != 1)) {
          throw OutputError(describe + " is not " + kind);
        }
        read(a, &value);
      });
      return value;
    });
  }
  void ListRuns(const std::string& group, std::vector<std::string>* runs) const {
    H5::Group g = file->openGroup(group.empty() ? "/" : group);
    const hsize_t n = g.getNumObjs();
    for (hsize_t i = 0; i < n; ++i) {
      const std::string name = g.getObjnameByIdx(i);
      if (g.childObjType(name) != H5O_TYPE_GROUP) continue;
      const std::string child = group + "/" + name;
      H5::Group c = g.openGroup(name);
      if (c.nameExists("t") && c.childObjType("t") == H5O_TYPE_DATASET) {
        runs->push_back(child.substr(1));
      }
      ListRuns(child, runs);
    }
  }
};

TraceReader::TraceReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw OutputError("cannot open trace file " + Quote(path) + ": " + ErrnoText(errno));
  }
  Guarded("cannot open trace file " + Quote(path), [&] {
    if (!H5::H5File::isHdf5(path)) {
      throw OutputError("cannot open trace file " + Quote(path) + ": not an HDF5 file");
    }
    impl_->file = std::make_unique<H5::H5File>(path, H5F_ACC_RDONLY);
  });
}

TraceReader::~TraceReader() {
  std::lock_guard<std::mutex> lock(Hdf5Mutex());
  SilenceHdf5();
  CloseQuietly(impl_->file);
}

std::vector<std::string> TraceReader::ListRuns() const {
  return Guarded("cannot list the runs of " + Quote(impl_->path), [&] {
    std::vector<std::string> runs;
    impl_->ListRuns("", &runs);
    return runs;
  });
}

std::vector<std::string> TraceReader::ListChildren(const std::string& group,
                                                   bool creation_order) const {
  return Guarded("cannot list " + impl_->Describe(group), [&] {
    const std::string abs = Absolute(group);
    if (!ObjectExists(*impl_->file, abs) ||
        (abs != "/" && impl_->file->childObjType(abs) != H5O_TYPE_GROUP)) {
      throw OutputError("no group " + impl_->Describe(group));
    }
    const H5::Group g = impl_->file->openGroup(abs);
    const bool indexed = creation_order && (CreationOrderFlags(g) & H5P_CRT_ORDER_INDEXED) != 0;
    std::vector<std::string> names;
    for (hsize_t i = 0; i < g.getNumObjs(); ++i) {
      names.push_back(indexed ? LinkNameByCreationOrder(g, i, impl_->Describe(group))
                              : g.getObjnameByIdx(i));
    }
    return names;
  });
}

bool TraceReader::Exists(const std::string& path) const {
  return Guarded("cannot look up " + impl_->Describe(path),
                 [&] { return ObjectExists(*impl_->file, Absolute(path)); });
}

bool TraceReader::IsDataset(const std::string& path) const {
  return Guarded("cannot look up " + impl_->Describe(path), [&] {
    const std::string abs = Absolute(path);
    return abs != "/" && ObjectExists(*impl_->file, abs) &&
           impl_->file->childObjType(abs) == H5O_TYPE_DATASET;
  });
}

bool TraceReader::HasAttribute(const std::string& object, const std::string& name) const {
  return Guarded("cannot read attribute " + Quote(name) + " of " + impl_->Describe(object), [&] {
    bool has = false;
    impl_->WithObject(object, [&](H5::H5Object& o) { has = o.attrExists(name); });
    return has;
  });
}

Eigen::MatrixXd TraceReader::ReadDataset(const std::string& path) const {
  return Guarded("cannot read " + impl_->Describe(path), [&] {
    H5::DataSet d = impl_->OpenDataSet(path);
    if (!OneOf(d.getTypeClass(), {H5T_FLOAT, H5T_INTEGER})) {
      throw OutputError(impl_->Describe(path) + " is not numeric");
    }
    H5::DataSpace space = d.getSpace();
    const int rank = space.getSimpleExtentNdims();
    if (rank > 2) throw OutputError(impl_->Describe(path) + " has rank " + std::to_string(rank));
    hsize_t dims[2] = {1, 1};
    if (rank > 0) space.getSimpleExtentDims(dims);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(dims[0], dims[1]);
    if (m.size() > 0) d.read(m.data(), H5::PredType::NATIVE_DOUBLE);
    return Eigen::MatrixXd(m);
  });
}

std::vector<std::uint64_t> TraceReader::ReadShape(const std::string& path) const {
  return Guarded("cannot read " + impl_->Describe(path), [&] {
    H5::DataSet d = impl_->OpenDataSet(path);
    H5::DataSpace space = d.getSpace();
    const int rank = space.getSimpleExtentNdims();
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    if (rank > 0) space.getSimpleExtentDims(dims.data());
    return std::vector<std::uint64_t>(dims.begin(), dims.end());
  });
}

std::string TraceReader::ReadUnits(const std::string& path) const {
  return ReadStringAttribute(path, "units");
}

double TraceReader::ReadScalar(const std::string& path) const {
  return Guarded("cannot read " + impl_->Describe(path), [&] {
    double value = 0;
    impl_->OpenScalar(path, {H5T_FLOAT, H5T_INTEGER}, "a numeric scalar")
        .read(&value, H5::PredType::NATIVE_DOUBLE);
    return value;
  });
}

std::int64_t TraceReader::ReadInteger(const std::string& path) const {
  return Guarded("cannot read " + impl_->Describe(path), [&] {
    std::int64_t value = 0;
    impl_->OpenScalar(path, {H5T_INTEGER}, "an integer scalar")
        .read(&value, H5::PredType::NATIVE_INT64);
    return value;
  });
}

std::string TraceReader::ReadString(const std::string& path) const {
  return Guarded("cannot read " + impl_->Describe(path), [&] {
    const H5::DataSet d = impl_->OpenScalar(path, {H5T_STRING}, "a scalar string");
    std::string value;
    d.read(value, d.getStrType());
    return value;
  });
}

std::string TraceReader::ReadStringAttribute(const std::string& object,
                                             const std::string& name) const {
  return impl_->ReadAttribute<std::string>(
      object, name, {H5T_STRING}, /*scalar=*/false, "a string",
      [](const H5::Attribute& a, std::string* value) { a.read(a.getStrType(), *value); });
}

std::uint64_t TraceReader::ReadUint64Attribute(const std::string& object,
                                               const std::string& name) const {
  return impl_->ReadAttribute<std::uint64_t>(object, name, {H5T_INTEGER}, /*scalar=*/true,
                                             "an integer scalar",
                                             [](const H5::Attribute& a, std::uint64_t* value) {
                                               a.read(H5::PredType::NATIVE_UINT64, value);
                                             });
}

double TraceReader::ReadNumberAttribute(const std::string& object, const std::string& name) const {
  return impl_->ReadAttribute<double>(
      object, name, {H5T_FLOAT, H5T_INTEGER}, /*scalar=*/true, "a numeric scalar",
      [](const H5::Attribute& a, double* value) { a.read(H5::PredType::NATIVE_DOUBLE, value); });
}

SummaryTable TraceReader::ReadSummary(const std::string& path) const {
  return Guarded("cannot read " + impl_->Describe(path), [&] {
    const H5::DataSet d = impl_->OpenDataSet(path);
    if (d.getTypeClass() != H5T_COMPOUND) {
      throw OutputError(impl_->Describe(path) + " is not a table");
    }
    return ReadSummaryDataset(d, impl_->Describe(path));
  });
}

}  // namespace stewart
