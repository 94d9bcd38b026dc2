// TraceReader's answers about what a file holds, and its errors: one line
// naming the file and the object, nothing printed by HDF5.
#include "stewart/io/hdf5_writer.h"

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/trace_test_support.h"

namespace stewart::trace_test {
namespace {

using ::testing::HasSubstr;

TEST_F(Hdf5Test, ReaderLooksUpObjectsAndAttributes) {
  TraceReader reader(WriteOneRunFile("trace.h5", "t", "a/b", 5));
  EXPECT_TRUE(reader.Exists("/"));
  EXPECT_TRUE(reader.Exists("a"));
  EXPECT_TRUE(reader.Exists("/a/b/t"));
  EXPECT_FALSE(reader.Exists("a/b/t/x"));  // below a dataset
  EXPECT_FALSE(reader.Exists("zzz"));
  EXPECT_TRUE(reader.IsDataset("a/b/q"));
  EXPECT_FALSE(reader.IsDataset("a/b"));
  EXPECT_FALSE(reader.IsDataset("/"));
  EXPECT_FALSE(reader.IsDataset("zzz"));
  EXPECT_TRUE(reader.HasAttribute("/", "spec_name"));
  EXPECT_TRUE(reader.HasAttribute("a/b", "seed"));
  EXPECT_FALSE(reader.HasAttribute("a/b", "zzz"));
  EXPECT_EQ(reader.ListChildren("/"), (std::vector<std::string>{"a"}));
  EXPECT_EQ(reader.ListRuns(), (std::vector<std::string>{"a/b"}));
  EXPECT_EQ(reader.ReadNumberAttribute("a/b", "seed"), 42.0);
  EXPECT_EQ(reader.ReadDataset("a/b/metrics/steps")(0, 0), 5e9);  // int64 through float64
  EXPECT_THROW(reader.ListChildren("a/b/t"), OutputError);        // a dataset
}

TEST_F(Hdf5Test, ReaderErrorsNameThePathAndPrintNothing) {
  const std::string path = WriteOneRunFile("trace.h5", "t", "hover", 5);
  WriteText(Path("not.h5"), "plain text, not HDF5");
  ::testing::internal::CaptureStderr();
  auto message = [](auto&& call) -> std::string {
    try {
      call();
    } catch (const OutputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string missing_file = message([&] { TraceReader r(Path("missing.h5")); });
  const std::string not_hdf5 = message([&] { TraceReader r(Path("not.h5")); });
  TraceReader reader(path);
  const std::string missing_dataset = message([&] { reader.ReadDataset("hover/zzz"); });
  const std::string group_as_dataset = message([&] { reader.ReadDataset("hover"); });
  const std::string missing_attribute =
      message([&] { reader.ReadStringAttribute("hover", "zzz"); });
  const std::string wrong_type = message([&] { reader.ReadStringAttribute("hover", "seed"); });
  const std::string not_number = message([&] { reader.ReadNumberAttribute("hover", "status"); });
  const std::string not_uint = message([&] { reader.ReadUint64Attribute("hover", "status_time"); });
  const std::string not_integer = message([&] { reader.ReadInteger("hover/metrics/peak_z"); });
  const std::string not_scalar = message([&] { reader.ReadScalar("hover/t"); });
  const std::string not_string = message([&] { reader.ReadString("hover/metrics/peak_z"); });
  const std::string not_table = message([&] { reader.ReadSummary("hover/t"); });
  const std::string bad_copy = message([&] {
    TraceFile other(Path("other.h5"), false, "t", kVersion);
    other.CopyFrom(Path("not.h5"), "/hover", "/hover");
  });
  const std::string printed = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(printed, "") << "HDF5 must not print";

  EXPECT_THAT(missing_file, HasSubstr(Path("missing.h5")));
  EXPECT_THAT(not_hdf5, HasSubstr(Path("not.h5")));
  EXPECT_THAT(missing_dataset, HasSubstr("/hover/zzz"));
  EXPECT_THAT(missing_dataset, HasSubstr(path));
  EXPECT_THAT(group_as_dataset, HasSubstr("not a dataset"));
  EXPECT_THAT(missing_attribute, HasSubstr("zzz"));
  EXPECT_THAT(wrong_type, HasSubstr("'seed' of '/hover' of '" + path + "' is not a string"));
  EXPECT_THAT(not_number, HasSubstr("is not a numeric scalar"));
  EXPECT_THAT(not_uint, HasSubstr("is not an integer scalar"));
  EXPECT_THAT(not_integer,
              HasSubstr("'/hover/metrics/peak_z' of '" + path + "' is not an integer scalar"));
  EXPECT_THAT(not_scalar, HasSubstr("is not a numeric scalar"));
  EXPECT_THAT(not_string, HasSubstr("is not a scalar string"));
  EXPECT_THAT(not_table, HasSubstr("not a table"));
  EXPECT_THAT(bad_copy, HasSubstr(Path("not.h5")));
  for (const std::string& m : {missing_file, not_hdf5, missing_dataset, bad_copy}) {
    EXPECT_EQ(m.find('\n'), std::string::npos) << "one line: " << m;
  }
}

}  // namespace
}  // namespace stewart::trace_test
