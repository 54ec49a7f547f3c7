// The pure parts of `sempp ensemble`: --vary specs, the Cartesian product and its directory names,
// the [ensemble] table, and the mean and standard deviation over replicas' tables.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "sempp/core/error.hpp"
#include "sempp/io/ensemble.hpp"
#include "sempp/io/scenario_file.hpp"

namespace sempp::io {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(Vary, SplitsValuesAtTopLevelCommas) {
  const Vary v = parse_vary(" stages.relax.processes = [], [\"density\", \"membrane\"] ,'a,b'", "--vary x");
  EXPECT_EQ(v.key, "stages.relax.processes");
  EXPECT_EQ(v.values, (std::vector<std::string>{"[]", "[\"density\", \"membrane\"]", "'a,b'"}));
  EXPECT_EQ(parse_vary("system.temperature=298", "o").values, std::vector<std::string>{"298"});
}

TEST(Vary, RejectsMalformedEntriesNamingThem) {
  EXPECT_EQ(error_of([] { parse_vary("system.temperature", "--vary T"); }), "--vary T: expected KEY.PATH=V1,V2,...");
  EXPECT_NE(error_of([] { parse_vary("=1,2", "o"); }).find("the key is missing"), std::string::npos);
  EXPECT_NE(error_of([] { parse_vary("a.b=1,,2", "o"); }).find("empty value"), std::string::npos);
  EXPECT_NE(error_of([] { parse_vary("a.b=1,1", "o"); }).find("value 1 is given twice"), std::string::npos);
  EXPECT_NE(error_of([] { parse_vary("a.b=\"x y\",x-y", "o"); }).find("give the same directory name"), std::string::npos);
  EXPECT_NE(error_of([] { parse_vary("system.seed=1,2", "o"); }).find("--seed"), std::string::npos);
  EXPECT_NE(error_of([] { parse_vary("ensemble.replicas=1,2", "o"); }).find("cannot be varied"), std::string::npos);
}

TEST(Product, FirstListVariesSlowestAndNamesAreLabels) {
  const auto vs = cartesian_product({parse_vary("system.temperature=0,298", "a"),
                                     parse_vary("cell_types.cell.inter_strength=0.2,0.4,0.6", "b")});
  ASSERT_EQ(vs.size(), 6u);
  EXPECT_EQ(vs[0].name, "temperature=0_inter_strength=0.2");
  EXPECT_EQ(vs[2].name, "temperature=0_inter_strength=0.6");
  EXPECT_EQ(vs[3].name, "temperature=298_inter_strength=0.2");
  EXPECT_EQ(vs[5].overrides(), (std::vector<std::string>{"system.temperature=298", "cell_types.cell.inter_strength=0.6"}));
  const auto none = cartesian_product({});
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none[0].name, "base");
  EXPECT_TRUE(none[0].overrides().empty());
}

TEST(Product, SharedLastComponentsUseFullPathsAndUnsafeCharactersAreReplaced) {
  EXPECT_EQ(variation_name({{"stages.grow.dt", "1e-3"}, {"stages.relax.dt", "2e-3"}}),
            "stages.grow.dt=1e-3_stages.relax.dt=2e-3");
  EXPECT_EQ(variation_name({{"cell_types.cell.radius", "\"10 um\""}}), "radius=10-um");
  EXPECT_EQ(variation_name({{"stages.relax.processes", "[]"}}), "processes=none");
  EXPECT_EQ(variation_name({{"a.path", "x/../y"}}), "path=x-..-y");
}

TEST(Product, RejectsAKeyVariedTwice) {
  EXPECT_NE(error_of([] { cartesian_product({parse_vary("a.b=1", "--vary a.b=1"), parse_vary("a.b=2", "--vary a.b=2")}); })
                .find("--vary a.b=2: a.b is varied twice"),
            std::string::npos);
}

TEST(Spec, CommandLineReplacesTheFilesTable) {
  const toml::table t = parse_toml("[ensemble]\nreplicas = 3\nvary = [\"a.b=1,2\", \"c.d=x\"]\n", "t");
  const EnsembleSpec file = ensemble_spec(t, std::nullopt, {});
  EXPECT_EQ(file.replicas, 3);
  ASSERT_EQ(file.vary.size(), 2u);
  EXPECT_EQ(file.vary[1].origin, "ensemble.vary[1] = \"c.d=x\"");
  const EnsembleSpec cli = ensemble_spec(t, 5, {"e.f=7,8"});
  EXPECT_EQ(cli.replicas, 5);
  ASSERT_EQ(cli.vary.size(), 1u);
  EXPECT_EQ(cli.vary[0].key, "e.f");
  EXPECT_EQ(ensemble_spec(toml::table{}, std::nullopt, {}).replicas, 1);
  EXPECT_NE(error_of([&] { ensemble_spec(t, 0, {}); }).find("--replicas must be >= 1"), std::string::npos);
}

TEST(Stats, MeanAndSampleStandardDeviationPerRow) {
  const Table a = parse_table("time,x,y\n0,1,10\n1,2,10\n", "a");
  const Table b = parse_table("time,x,y\n0,3,10\n1,6,10\n", "b");
  const Table c = parse_table("time,x,y\n0,5,10\n1,7,10\n", "c");
  const ReplicaStats s = replica_stats({a, b, c}, {"a", "b", "c"});
  EXPECT_EQ(s.replicas, 3u);
  EXPECT_EQ(s.columns, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(s.times, (std::vector<double>{0, 1}));
  EXPECT_DOUBLE_EQ(s.mean[0][0], 3.0);
  EXPECT_DOUBLE_EQ(s.sd[0][0], 2.0);  // deviations -2, 0, 2: sqrt(8 / 2)
  EXPECT_DOUBLE_EQ(s.mean[1][0], 5.0);
  EXPECT_DOUBLE_EQ(s.sd[1][0], std::sqrt(7.0));  // -3, 1, 2: sqrt(14 / 2)
  EXPECT_DOUBLE_EQ(s.sd[0][1], 0.0);
  const ReplicaStats one = replica_stats({a}, {"a"});
  EXPECT_DOUBLE_EQ(one.sd[1][0], 0.0);
}

TEST(Stats, ReplicasMustShareRowsTimesAndColumns) {
  const Table a = parse_table("time,x\n0,1\n1,2\n", "a");
  EXPECT_NE(error_of([&] { replica_stats({a, parse_table("time,x\n0,1\n", "b")}, {"v r0", "v r1"}); })
                .find("runs v r0 and v r1 differ in the rows of observables.csv (2 and 1)"),
            std::string::npos);
  EXPECT_NE(error_of([&] { replica_stats({a, parse_table("time,x\n0,1\n2,2\n", "b")}, {"v r0", "v r1"}); })
                .find("runs v r0 and v r1 differ in the time of row 2"),
            std::string::npos);
  EXPECT_NE(error_of([&] { replica_stats({a, parse_table("time,z\n0,1\n1,2\n", "b")}, {"v r0", "v r1"}); })
                .find("differ in the columns"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_table("time,x\n0,abc\n", "f.csv"); }).find("f.csv:2: column x: \"abc\" is not a number"),
            std::string::npos);
}

TEST(Summary, UnionOfColumnsWithEmptyCellsAndQuotedValues) {
  const auto vs = cartesian_product({parse_vary("stages.relax.processes=[],[\"density\"]", "o")});
  const ReplicaStats plain = replica_stats({parse_table("time,n\n0,1\n", "a")}, {"a"});
  const ReplicaStats dens = replica_stats({parse_table("time,n,d\n0,2,5\n", "b"), parse_table("time,n,d\n0,4,7\n", "c")},
                                          {"b", "c"});
  const std::string csv = summary_csv({"stages.relax.processes"}, {{&vs[0], plain}, {&vs[1], dens}});
  EXPECT_EQ(csv,
            "stages.relax.processes,replicas,time,n_mean,n_sd,d_mean,d_sd\n"
            "[],1,0,1,0,,\n"
            "\"[\"\"density\"\"]\",2,0,3,1.4142135623730951,6,1.4142135623730951\n");
}

}  // namespace
}  // namespace sempp::io
