// Internal to lib/stewart/io/: groups, links, datasets and attributes of an
// open HDF5 file, and the RAII that closes what the C API opens. Every
// function here must be called with Hdf5Mutex() held (hdf5_error.h).
#pragma once

#include <memory>
#include <string>

#include <H5Cpp.h>

#include "stewart/io/output_error.h"

namespace stewart::io_detail {

/// Owns an id of HDF5's C API (a property list, a group) and closes it with
/// `close` (H5Pclose, H5Gclose, ...). Throws H5::Exception with the message
/// `failure` if the id is invalid, so that a failed open never reaches a
/// close.
class Hdf5Handle {
 public:
  Hdf5Handle(hid_t id, herr_t (*close)(hid_t), const std::string& failure);
  ~Hdf5Handle() { close_(id_); }
  Hdf5Handle(const Hdf5Handle&) = delete;
  Hdf5Handle& operator=(const Hdf5Handle&) = delete;
  hid_t id() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

/// Closes an HDF5 object of the C++ API, swallowing a failure; a handle
/// whose close failed is leaked rather than destroyed, because the C++ API's
/// destructors print their close errors.
template <typename T>
void CloseQuietly(std::unique_ptr<T>& object) {
  if (!object) return;
  try {
    object->close();
    object.reset();
  } catch (const H5::Exception&) {
    H5Eclear2(H5E_DEFAULT);
    (void)object.release();
  }
}

/// True if every component of `path` exists, each but the last being a group.
bool ObjectExists(const H5::H5Location& root, const std::string& path);

/// Throws OutputError ("<what>: ...", naming `file`) if `path` exists, or if
/// a prefix of it is not a group (so intermediate groups cannot be created).
void RequireFreePath(const H5::H5Location& root, const std::string& path, const std::string& what,
                     const std::string& file);

/// Calls f(H5::H5Object&) on the group or dataset at the absolute path `abs`
/// of `file`; `describe` names it in errors (OutputError).
template <typename F>
void WithObjectAt(const H5::H5File& file, const std::string& abs, const std::string& describe,
                  F&& f) {
  if (!ObjectExists(file, abs)) throw OutputError("no object " + describe);
  if (abs == "/" || file.childObjType(abs) == H5O_TYPE_GROUP) {
    H5::Group g = file.openGroup(abs);
    f(static_cast<H5::H5Object&>(g));
  } else if (file.childObjType(abs) == H5O_TYPE_DATASET) {
    H5::DataSet d = file.openDataSet(abs);
    f(static_cast<H5::H5Object&>(d));
  } else {
    throw OutputError(describe + " is neither a group nor a dataset");
  }
}

/// Makes the groups created with the group- or file-creation property list
/// `plist` track and index the creation order of their links, so that
/// readers (h5py) list runs and datasets in the order they were written:
/// spec order.
void TrackCreationOrder(hid_t plist, const std::string& what);

/// Creates the group `path` (absolute, or relative to `where`), which must
/// not exist and whose parent must, tracking creation order.
void CreateTrackedGroup(const H5::H5Location& where, const std::string& path);

/// Creates the missing groups of `path` ("/a/b/c": "/a", "/a/b" and, when
/// `itself`, "/a/b/c"), each tracking creation order.
void CreateGroups(const H5::H5Location& file, const std::string& path, bool itself);

/// A link-creation property list creating intermediate groups, UTF-8 names.
H5::LinkCreatPropList IntermediateGroups();

/// A variable-length UTF-8 string type.
H5::StrType VariableString();
/// A dataset-creation property list of the compact layout (a scalar's).
H5::DSetCreatPropList CompactLayout();
/// A fixed-length (`bytes`), null-padded UTF-8 string type.
H5::StrType FixedString(std::size_t bytes);

/// Creates the dataset `name` of `where` (which must not exist) with the
/// dataset-creation property list `dcpl` and HDF5's default link-creation
/// and dataset-access lists. The C++ API's createDataSet passes its DEFAULT
/// lists, which are lists of their own, not HDF5's defaults: H5Dcreate2
/// then copies the access list into every dataset and frees it at its close,
/// much of the cost of creating a small dataset.
H5::DataSet CreateDataSet(const H5::H5Location& where, const std::string& name,
                          const H5::DataType& type, const H5::DataSpace& space, hid_t dcpl);

/// Sets (creating or replacing) the scalar string attribute `name`.
void SetStringAttribute(H5::H5Object& object, const std::string& name, const std::string& value);

/// The handles the attributes and scalars of new objects are written with,
/// made once for many (AddStringAttribute, WriteScalarAt).
struct NewObjectTypes {
  H5::StrType text = VariableString();
  H5::DataSpace scalar{H5S_SCALAR};
  H5::DSetCreatPropList compact = CompactLayout();  // a scalar dataset's layout
};

/// Creates the scalar string attribute `name` (of types.text), which
/// `object` must not have yet (an object just created).
void AddStringAttribute(H5::H5Object& object, const std::string& name, const std::string& value,
                        const NewObjectTypes& types);

/// Sets (creating or replacing) the scalar attribute `name` of `file_type`
/// holding `value` (of `memory_type`).
template <typename T>
void SetScalarAttribute(H5::H5Object& object, const std::string& name,
                        const H5::PredType& file_type, const H5::PredType& memory_type, T value) {
  if (object.attrExists(name)) object.removeAttr(name);
  H5::Attribute attribute = object.createAttribute(name, file_type, H5::DataSpace(H5S_SCALAR));
  attribute.write(memory_type, &value);
}

/// Creates the scalar dataset `name` of `where` (compact layout) holding
/// *value (of `memory_type`), with the string attribute `units`.
void WriteScalarAt(const H5::H5Location& where, const std::string& name,
                   const H5::PredType& file_type, const H5::PredType& memory_type,
                   const void* value, const std::string& units);
/// The same with the handles of `types`.
void WriteScalarAt(const H5::H5Location& where, const std::string& name,
                   const H5::PredType& file_type, const H5::PredType& memory_type,
                   const void* value, const std::string& units, const NewObjectTypes& types);

}  // namespace stewart::io_detail
