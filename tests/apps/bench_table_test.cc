// grasp-bench's results table: CSV that reads back to the same values, torn and foreign
// files, merging shards, the summary.
#include "apps/bench_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>


namespace grasp::io {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

BenchRow SampleRow(long index, const std::string& file) {
  BenchRow row = EmptyRow(index, file);
  row["status"] = "success";
  row["message"] = "a \"quoted\", comma'd\nmessage ";
  row["triangles"] = 16380;
  row["watertight"] = true;
  row["load_seconds"] = 0.1;
  row["total_seconds"] = 1.0 / 3.0;
  row["best_ranking_value"] = -1.2345678901234567e-7;
  row["settings"] = "00000000000000aa";
  row["dataset"] = "3:00000000000000bb";
  return row;
}

TEST(BenchTableTest, CsvReadsBackToTheSameValues) {
  const BenchRow row = SampleRow(2, "dir/a, b.obj");
  const BenchTable table = ParseBenchCsv(CsvHeader() + RowToCsv(row), "r.csv");
  ASSERT_EQ(table.rows.size(), 1u);
  EXPECT_EQ(table.torn_bytes, 0u);
  BenchRow expected = row;
  expected["message"] = "a \"quoted\", comma'd message ";  // newlines become spaces
  EXPECT_EQ(table.rows[0], expected);
  // Doubles keep every bit; nulls stay null; one line per row.
  EXPECT_EQ(table.rows[0]["total_seconds"].get<double>(), 1.0 / 3.0);
  EXPECT_TRUE(table.rows[0]["rank_seconds"].is_null());
  const std::string line = RowToCsv(row);
  EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1);
}

TEST(BenchTableTest, TornLastLineIsSetAsideAndForeignFilesRefused) {
  const std::string two = CsvHeader() + RowToCsv(SampleRow(0, "a.obj")) + RowToCsv(SampleRow(1, "b.obj"));
  const BenchTable torn = ParseBenchCsv(two.substr(0, two.size() - 20), "r.csv");
  EXPECT_EQ(torn.rows.size(), 1u);
  EXPECT_GT(torn.torn_bytes, 0u);
  // Case: another header.
  EXPECT_THAT([] { ParseBenchCsv("index,file\n0,a.obj\n", "old.csv"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("old.csv:1: not a grasp-bench results file")));
  // Case: a line with a field missing.
  std::string line = RowToCsv(SampleRow(0, "a.obj"));
  line.erase(line.rfind(','), 1);
  EXPECT_THAT([&] { ParseBenchCsv(CsvHeader() + line, "r.csv"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("r.csv:2: ")));
  // Case: a value of the wrong type names its column.
  BenchRow bad = SampleRow(0, "a.obj");
  bad["triangles"] = "many";
  EXPECT_THAT([&] { ParseBenchCsv(CsvHeader() + RowToCsv(bad), "r.csv"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("triangles = 'many'")));
}

TEST(BenchTableTest, MergeSortsShardsAndRefusesOverlapAndOtherRuns) {
  BenchTable a, b;
  a.rows = {SampleRow(0, "a.obj"), SampleRow(2, "c.obj")};
  b.rows = {SampleRow(1, "b.obj")};
  const std::vector<BenchRow> merged = MergeTables({{"a.csv", a}, {"b.csv", b}});
  ASSERT_EQ(merged.size(), 3u);
  for (long i = 0; i < 3; ++i) EXPECT_EQ(merged[i]["index"].get<long>(), i);
  EXPECT_THAT([&] { MergeTables({{"a.csv", a}, {"a2.csv", a}}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("a2.csv: mesh 0 (a.obj) is also in a.csv")));
  BenchTable other = b;
  other.rows[0]["settings"] = "00000000000000cc";
  EXPECT_THAT([&] { MergeTables({{"a.csv", a}, {"c.csv", other}}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("c.csv: settings 00000000000000cc differ")));
  other = b;
  other.rows[0]["dataset"] = "4:00000000000000bb";
  EXPECT_THAT([&] { MergeTables({{"a.csv", a}, {"d.csv", other}}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not shards of one dataset")));
}

TEST(BenchTableTest, SummaryTotalsMediansAndSlowest) {
  std::vector<BenchRow> rows;
  for (int i = 0; i < 3; ++i) {
    BenchRow r = SampleRow(i, "m" + std::to_string(i) + ".obj");
    r["total_seconds"] = 1.0 + i;
    r["load_seconds"] = 0.5;
    r["bvh_seconds"] = 0.5;
    r["equilibrium_kept"] = 10;
    rows.push_back(r);
  }
  rows[1]["status"] = "load_error";
  const json s = SummariseRows(rows);
  EXPECT_EQ(s["meshes"], 3);
  EXPECT_EQ(s["status"]["success"], 2);
  EXPECT_EQ(s["totals"]["equilibrium_kept"], 30);
  EXPECT_DOUBLE_EQ(s["totals"]["total_over_load_and_bvh"].get<double>(), 6.0 / 3.0);
  EXPECT_DOUBLE_EQ(s["medians"]["total_seconds"].get<double>(), 2.0);
  EXPECT_EQ(s["slowest"][0]["file"], "m2.obj");
  EXPECT_EQ(s["failed"].size(), 1u);
  EXPECT_THAT(FormatSummary(s), HasSubstr("total / (load + BVH) = 2.00"));
}

}  // namespace
}  // namespace grasp::io
