#include "stewart/io/hdf5_objects.h"

#include <vector>

#include "stewart/io/message_text.h"
#include "stewart/io/object_path.h"

namespace stewart::io_detail {

Hdf5Handle::Hdf5Handle(hid_t id, herr_t (*close)(hid_t), const std::string& failure)
    : id_(id), close_(close) {
  if (id_ < 0) throw H5::IdComponentException("Hdf5Handle", failure);
}

bool ObjectExists(const H5::H5Location& root, const std::string& path) {
  std::string prefix;
  const std::vector<std::string> parts = SplitPath(path);
  if (parts.empty()) return true;  // the root
  for (std::size_t i = 0; i < parts.size(); ++i) {
    prefix += "/" + parts[i];
    if (!root.nameExists(prefix)) return false;
    if (i + 1 < parts.size() && root.childObjType(prefix) != H5O_TYPE_GROUP) return false;
  }
  return true;
}

void RequireFreePath(const H5::H5Location& root, const std::string& path, const std::string& what,
                     const std::string& file) {
  std::string prefix;
  const std::vector<std::string> parts = SplitPath(path);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    prefix += "/" + parts[i];
    if (!root.nameExists(prefix)) return;
    if (i + 1 == parts.size()) {
      throw OutputError(what + ": " + file + " already holds " + Quote(path));
    }
    if (root.childObjType(prefix) != H5O_TYPE_GROUP) {
      throw OutputError(what + ": " + Quote(prefix) + " of " + file + " is not a group");
    }
  }
}

void TrackCreationOrder(hid_t plist, const std::string& what) {
  if (H5Pset_link_creation_order(plist, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED) < 0) {
    throw H5::PropListIException("H5Pset_link_creation_order", what);
  }
}

void CreateTrackedGroup(const H5::H5Location& where, const std::string& path) {
  H5::LinkCreatPropList lcpl;
  lcpl.setCharEncoding(H5T_CSET_UTF8);
  // The C++ API of HDF5 1.10 has no group-creation property list class.
  const Hdf5Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), &H5Pclose,
                        "cannot create a group-creation property list");
  TrackCreationOrder(gcpl.id(), "cannot track creation order");
  const Hdf5Handle group(
      H5Gcreate2(where.getId(), path.c_str(), lcpl.getId(), gcpl.id(), H5P_DEFAULT), &H5Gclose,
      "cannot create group " + path);
}

void CreateGroups(const H5::H5Location& file, const std::string& path, bool itself) {
  const std::vector<std::string> parts = SplitPath(path);
  std::string prefix;
  for (std::size_t i = 0; i + (itself ? 0 : 1) < parts.size(); ++i) {
    prefix += "/" + parts[i];
    if (!file.nameExists(prefix)) CreateTrackedGroup(file, prefix);
  }
}

H5::LinkCreatPropList IntermediateGroups() {
  H5::LinkCreatPropList lcpl;
  lcpl.setCreateIntermediateGroup(true);
  lcpl.setCharEncoding(H5T_CSET_UTF8);
  return lcpl;
}

H5::StrType VariableString() {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  return type;
}

H5::StrType FixedString(std::size_t bytes) {
  H5::StrType type(H5::PredType::C_S1, bytes);
  type.setStrpad(H5T_STR_NULLPAD);
  type.setCset(H5T_CSET_UTF8);
  return type;
}

H5::DataSet CreateDataSet(const H5::H5Location& where, const std::string& name,
                          const H5::DataType& type, const H5::DataSpace& space, hid_t dcpl) {
  const hid_t id = H5Dcreate2(where.getId(), name.c_str(), type.getId(), space.getId(), H5P_DEFAULT,
                              dcpl, H5P_DEFAULT);
  if (id < 0) throw H5::DataSetIException("H5Dcreate2", "cannot create dataset " + Quote(name));
  H5::DataSet dataset(id);  // takes a reference of its own
  H5Idec_ref(id);
  return dataset;
}

void SetStringAttribute(H5::H5Object& object, const std::string& name, const std::string& value) {
  if (object.attrExists(name)) object.removeAttr(name);
  const H5::StrType type = VariableString();
  H5::Attribute attribute = object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  attribute.write(type, value);
}

void AddStringAttribute(H5::H5Object& object, const std::string& name, const std::string& value,
                        const NewObjectTypes& types) {
  H5::Attribute attribute = object.createAttribute(name, types.text, types.scalar);
  attribute.write(types.text, value);
}

H5::DSetCreatPropList CompactLayout() {
  H5::DSetCreatPropList compact;
  compact.setLayout(H5D_COMPACT);
  return compact;
}

void WriteScalarAt(const H5::H5Location& where, const std::string& name,
                   const H5::PredType& file_type, const H5::PredType& memory_type,
                   const void* value, const std::string& units) {
  WriteScalarAt(where, name, file_type, memory_type, value, units, NewObjectTypes{});
}

void WriteScalarAt(const H5::H5Location& where, const std::string& name,
                   const H5::PredType& file_type, const H5::PredType& memory_type,
                   const void* value, const std::string& units, const NewObjectTypes& types) {
  H5::DataSet dataset = CreateDataSet(where, name, file_type, types.scalar, types.compact.getId());
  dataset.write(value, memory_type);
  AddStringAttribute(dataset, "units", units, types);
}

}  // namespace stewart::io_detail
