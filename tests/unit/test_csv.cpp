// The CSV module (core/csv.hpp): what the reader accepts and how it reports errors, and the two
// number formats of the writers (17 significant digits for the continuum commands, 10 for the
// analysis tables), which published files depend on byte for byte.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "demix/core/csv.hpp"
#include "demix/core/error.hpp"

namespace fs = std::filesystem;

namespace {

class Csv : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("demix-csv-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& text) {
    std::string name = "t";  // built step by step: GCC 12 warns falsely (-Wrestrict) on "t" + s + ".csv"
    name += std::to_string(n_++);
    name += ".csv";
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  /// The message of the InputError that reading `text` throws ("" if none).
  std::string read_error(const std::string& text) {
    try {
      (void)demix::CsvTable::read(file(text));
    } catch (const demix::InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
  int n_ = 0;
};

TEST_F(Csv, ReadsColumnsByNameSkippingCommentsAndBlankLines) {
  const std::string path =
      file("# written by a test\n\n t , phi_large\n0,0.5\n# a comment between rows\n1.5, 2e-3 \n\n");
  const demix::CsvTable t = demix::CsvTable::read(path);
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.names(), (std::vector<std::string>{"t", "phi_large"}));
  EXPECT_EQ(t.column("t"), (std::vector<double>{0.0, 1.5}));
  EXPECT_EQ(t.column("phi_large"), (std::vector<double>{0.5, 2e-3}));
  EXPECT_EQ(t.line_of(0), 4);
  EXPECT_EQ(t.line_of(1), 6);
  EXPECT_TRUE(t.has("t"));
  EXPECT_FALSE(t.has("phi_small"));
  EXPECT_TRUE(std::isnan(demix::CsvTable::read(file("a\nnan\n")).column("a")[0]));
}

TEST_F(Csv, ErrorsNameTheFileTheLineAndTheColumn) {
  EXPECT_NE(read_error("a,b\n1,2\n3,x\n").find(":3: column 'b': 'x' is not a number"), std::string::npos);
  EXPECT_NE(read_error("a,b\n1\n").find(":2: 1 fields, but the header has 2 columns"), std::string::npos);
  EXPECT_NE(read_error("a,a\n").find(":1: column 'a' appears twice in header"), std::string::npos);
  EXPECT_NE(read_error("a,,b\n").find(":1: empty column name in header"), std::string::npos);
  EXPECT_NE(read_error("# only a comment\n").find("has no header row"), std::string::npos);
  EXPECT_NE(read_error("a\n1e999\n").find("'1e999' is not a number"), std::string::npos);
  const demix::CsvTable t = demix::CsvTable::read(file("a,b\n1,2\n"));
  try {
    (void)t.column("c");
    FAIL() << "an absent column was returned";
  } catch (const demix::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has no column 'c' (columns: a, b)"), std::string::npos) << e.what();
  }
}

TEST(CsvFormat, Format17RoundTripsEveryDouble) {
  for (const double v : {0.1, 1.0 / 3.0, -2.5e-300, 6.02214076e23, std::numeric_limits<double>::max()}) {
    EXPECT_EQ(std::strtod(demix::format17(v).c_str(), nullptr), v) << demix::format17(v);
  }
  EXPECT_EQ(demix::format17(0.1), "0.10000000000000001");
  EXPECT_EQ(demix::format17(2.0), "2");
}

TEST(CsvFormat, AnalysisTablesHaveTenDigitsAndSpellNanAndInf) {
  const demix::NumericTable t{{"bin_center", "phi"},
                              {{0.1, 1.0 / 3.0},
                               {-1e-12, std::nan("")},
                               {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}}};
  EXPECT_EQ(demix::table_csv_text(t), "bin_center,phi\n0.1,0.3333333333\n-1e-12,nan\ninf,-inf\n");
}

}  // namespace
