// Engine building blocks: neighbour pairs against brute force, fixed-order reductions,
// permutations, the step graph and the strict case reader.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <mutex>
#include <random>

#include "engine/case.hpp"
#include "engine/fields.hpp"
#include "engine/graph.hpp"
#include "engine/grid.hpp"
#include "engine/parallel.hpp"
#include "engine/soa.hpp"

using namespace rb;

namespace {

struct Points {
  std::vector<double> x, y, r;
};

Points random_points(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  Points p;
  for (std::size_t k = 0; k < n; ++k) {
    p.x.push_back(static_cast<double>(g() % 100000) * 1e-5);
    p.y.push_back(static_cast<double>(g() % 100000) * 1e-5);
    p.r.push_back(0.004 + static_cast<double>(g() % 1000) * 4e-6);
  }
  return p;
}

}  // namespace

TEST(Grid, FindPairsMatchesBruteForceInCanonicalOrder) {
  const auto p = random_points(3000, 7);
  const double pad = 0.001;
  const PairList pairs = find_pairs(p.x, p.y, p.r, pad);
  PairList brute;
  for (std::uint32_t a = 0; a < p.x.size(); ++a)
    for (std::uint32_t b = a + 1; b < p.x.size(); ++b) {
      const double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a], c = p.r[a] + p.r[b] + pad;
      if (dx * dx + dy * dy < c * c) {
        brute.i.push_back(a);
        brute.j.push_back(b);
      }
    }
  ASSERT_GT(brute.size(), 1000u);
  EXPECT_EQ(pairs.i, brute.i);
  EXPECT_EQ(pairs.j, brute.j);
}

TEST(Grid, CrossPairsMatchBruteForce) {
  const auto a = random_points(500, 1), b = random_points(800, 2);
  const PairList pairs = find_cross_pairs(a.x, a.y, a.r, b.x, b.y, b.r, 0.0);
  std::size_t brute = 0;
  for (std::size_t p = 0; p < a.x.size(); ++p)
    for (std::size_t q = 0; q < b.x.size(); ++q) {
      const double dx = b.x[q] - a.x[p], dy = b.y[q] - a.y[p], c = a.r[p] + b.r[q];
      brute += dx * dx + dy * dy < c * c;
    }
  EXPECT_EQ(pairs.size(), brute);
  for (std::size_t k = 1; k < pairs.size(); ++k)
    EXPECT_TRUE(pairs.i[k - 1] < pairs.i[k] ||
                (pairs.i[k - 1] == pairs.i[k] && pairs.j[k - 1] < pairs.j[k]));
}

// Reaches spread over a factor of 40 (as smoothing lengths across a shock and into vacuum):
// every row holds exactly the points within max(reach_i, reach_j) + pad, and the rows are the
// same, in the same order, on one and two threads.
TEST(Grid, NeighbourRowsMatchBruteForceForWidelyVaryingReach) {
  auto p = random_points(3000, 11);
  std::mt19937_64 g(5);
  for (double& r : p.r) r *= 1.0 + static_cast<double>(g() % 40);
  const double pad = 0.0005;
  const std::size_t n_rows = 2500;  // the last 500 points only appear as neighbours
  Csr rows[2];
  for (int t : {1, 2}) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, t);
    NeighbourRows builder;
    rows[t - 1] = builder.build(p.x, p.y, p.r, pad, n_rows);
  }
  ASSERT_EQ(rows[0].rows(), n_rows);
  EXPECT_EQ(rows[0].offset, rows[1].offset);
  EXPECT_EQ(rows[0].item, rows[1].item);
  std::size_t total = 0;
  for (std::uint32_t a = 0; a < n_rows; ++a) {
    std::vector<std::uint32_t> brute,
        got(rows[0].item.begin() + rows[0].offset[a], rows[0].item.begin() + rows[0].offset[a + 1]);
    for (std::uint32_t b = 0; b < p.x.size(); ++b) {
      const double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a];
      const double c = std::max(p.r[a], p.r[b]) + pad;
      if (b != a && dx * dx + dy * dy < c * c) brute.push_back(b);
    }
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, brute) << "row " << a;
    total += brute.size();
  }
  EXPECT_GT(total, 50000u);
  // Padded to whole lanes: the same entries in the same order, then copies of the filler.
  NeighbourRows padded_builder;
  const std::uint32_t filler = 99999;
  const Csr padded = padded_builder.build(p.x, p.y, p.r, pad, n_rows, 8, filler);
  for (std::uint32_t a = 0; a < n_rows; ++a) {
    const std::uint32_t len = rows[0].offset[a + 1] - rows[0].offset[a];
    const std::uint32_t plen = padded.offset[a + 1] - padded.offset[a];
    ASSERT_EQ(plen % 8, 0u);
    ASSERT_EQ(plen, (len + 7) / 8 * 8) << "row " << a;
    for (std::uint32_t k = 0; k < plen; ++k)
      ASSERT_EQ(padded.item[padded.offset[a] + k],
                k < len ? rows[0].item[rows[0].offset[a] + k] : filler)
          << "row " << a << " entry " << k;
  }
}

TEST(Grid, RowsOfListsEveryIndexUnderItsKeyInOrder) {
  const auto p = random_points(1000, 3);
  const PairList pairs = find_pairs(p.x, p.y, p.r, 0.0);
  const Csr csr = rows_of(pairs.j, p.x.size());
  EXPECT_EQ(csr.item.size(), pairs.size());
  for (std::size_t e = 0; e < p.x.size(); ++e)
    for (auto k = csr.offset[e]; k < csr.offset[e + 1]; ++k) {
      EXPECT_EQ(pairs.j[csr.item[k]], e);
      if (k > csr.offset[e]) {
        EXPECT_LT(csr.item[k - 1], csr.item[k]);
      }
    }
}

TEST(Grid, MortonOrderIsAPermutation) {
  const auto p = random_points(2000, 4);
  auto order = morton_order(p.x, p.y, 0.01);
  std::sort(order.begin(), order.end());
  for (std::uint32_t k = 0; k < order.size(); ++k) ASSERT_EQ(order[k], k);
}

TEST(Parallel, OrderedSumIsIdenticalOnOneAndTwoThreads) {
  std::vector<double> v(100003);
  std::mt19937_64 g(5);
  for (auto& x : v) x = static_cast<double>(g() % 1000000) * 1e-7 - 0.05;
  auto sum = [&] {
    return ordered_sum(v.size(), [&](std::size_t b, std::size_t e) {
      double s = 0;
      for (std::size_t k = b; k < e; ++k) s += v[k];
      return s;
    });
  };
  double s1, s2;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    s1 = sum();
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    s2 = sum();
  }
  EXPECT_EQ(s1, s2);  // bit-identical, not merely close
}

namespace {
struct TwoFields {
  std::vector<double> a;
  std::vector<int> b;
  template <class V>
  void visit_fields(V&& v) {
    v("a", a);
    v("b", b);
  }
};
}  // namespace

TEST(Soa, PermuteStoreAppliesOnePermutationToAllFields) {
  TwoFields s{{10, 20, 30}, {1, 2, 3}};
  const std::vector<std::uint32_t> p = {2, 0, 1};
  permute_store(s, p);
  EXPECT_EQ(s.a, (std::vector<double>{30, 10, 20}));
  EXPECT_EQ(s.b, (std::vector<int>{3, 1, 2}));
}

TEST(StepGraph, RunsStagesInOrderAndRefusesConflictingWrites) {
  StepGraph g;
  std::vector<std::string> log;
  std::mutex m;
  auto rec = [&](std::string s) {
    return [&, s](const StepContext&) {
      std::lock_guard lock(m);
      log.push_back(s);
    };
  };
  g.add(Stage::kIntegrate, "c", {"f"}, {"v"}, rec("c"));
  g.add(Stage::kPredict, "a", {}, {"x"}, rec("a"));
  g.add(Stage::kForces, "b", {"x"}, {"f"}, rec("b"));
  g.build();
  StepContext c0, c1;
  c1.t_s = 1.0;
  c1.step = 1;
  g.run(c0);
  g.run(c1);
  EXPECT_EQ(log, (std::vector<std::string>{"a", "b", "c", "a", "b", "c"}));
  EXPECT_NE(g.dot().find("cluster_0_3"), std::string::npos);

  StepGraph bad;
  bad.add(Stage::kForces, "p", {}, {"f"}, [](const StepContext&) {});
  bad.add(Stage::kForces, "q", {}, {"f"}, [](const StepContext&) {});
  EXPECT_THROW(bad.build(), std::logic_error);
}

TEST(StepGraph, LevelsRunApartAndAccessIsChecked) {
  // A fast task runs only when its level is run, and the DOT shows both levels.
  StepGraph g;
  int fast = 0, slow = 0;
  g.add(Level::kFast, Stage::kForces, "gas", {"gas.x"}, {"gas.f"}, [&](const StepContext& c) {
    EXPECT_EQ(c.level, Level::kFast);
    ++fast;
  });
  g.add(Stage::kForces, "rock", {"disks.x"}, {"disks.f"}, [&](const StepContext&) { ++slow; });
  g.build();
  StepContext c;
  g.run(Level::kFast, c);
  g.run(Level::kFast, c);
  g.run(Level::kSlow, c);
  EXPECT_EQ(fast, 2);
  EXPECT_EQ(slow, 1);
  EXPECT_TRUE(g.has_tasks(Level::kFast));
  const std::string dot = g.dot();
  EXPECT_NE(dot.find("fast level"), std::string::npos);
  EXPECT_NE(dot.find("slow level"), std::string::npos);

  // A read racing a write in one stage is refused, as are a write and an accumulation of one
  // field; the same names on different levels or stages are fine.
  auto nop = [](const StepContext&) {};
  StepGraph race;
  race.add(Stage::kForces, "w", {}, {"disks.f"}, nop);
  race.add(Stage::kForces, "r", {"disks.f"}, {}, nop);
  EXPECT_THROW(race.build(), std::logic_error);
  StepGraph mixed;
  mixed.add(Stage::kCoupling, "w", {}, {"disks.f"}, nop);
  mixed.add(Level::kSlow, Stage::kCoupling, "a", {}, {}, nop, {"disks.f"});
  EXPECT_THROW(mixed.build(), std::logic_error);
  StepGraph apart;
  apart.add(Level::kFast, Stage::kForces, "w", {}, {"disks.f"}, nop);
  apart.add(Stage::kForces, "r", {"disks.f"}, {}, nop);
  EXPECT_NO_THROW(apart.build());

  // Tasks accumulating into one field run one after the other, in attach order, every time.
  StepGraph acc;
  std::vector<int> order;
  for (int k = 0; k < 4; ++k)
    acc.add(Level::kSlow, Stage::kCoupling, "acc" + std::to_string(k), {}, {},
            [&order, k](const StepContext&) { order.push_back(k); }, {"disks.f_cpl"});
  acc.build();
  for (int rep = 0; rep < 20; ++rep) acc.run(c);
  ASSERT_EQ(order.size(), 80u);
  for (std::size_t k = 0; k < order.size(); ++k) EXPECT_EQ(order[k], static_cast<int>(k % 4));
}

TEST(StepGraph, NamesAreCheckedAgainstTheStoresFields) {
  // Against the catalog of a scene's stores: a field, a group and a module's resource resolve;
  // a typo is refused at build, naming the task; a group and one of its fields conflict.
  Scene scene;
  const FieldCatalog catalog(scene, {"dem"});
  EXPECT_EQ(catalog.resolve("disks.fx_cpl", "t"), std::vector<std::string>{"disks.fx_cpl"});
  EXPECT_EQ(catalog.resolve("disks.position", "t"),
            (std::vector<std::string>{"disks.x", "disks.y", "disks.theta"}));
  EXPECT_EQ(catalog.resolve("dem.crack_log", "t"), std::vector<std::string>{"dem.crack_log"});
  auto nop = [](const StepContext&) {};
  StepGraph typo;
  typo.add(Stage::kForces, "dem.forces", {"disks.postion"}, {"contacts.forces"}, nop);
  try {
    typo.build(&catalog);
    ADD_FAILURE() << "a misspelt field was accepted";
  } catch (const std::logic_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("task dem.forces declares disks.postion"), std::string::npos) << m;
    EXPECT_NE(m.find("disks.position"), std::string::npos) << m;  // what the store offers
  }
  StepGraph foreign;  // a resource of a module the case lacks
  foreign.add(Stage::kForces, "x", {"fem.mesh"}, {}, nop);
  EXPECT_THROW(foreign.build(&catalog), std::logic_error);
  StepGraph overlap;  // one task writes the group, another reads one of its fields
  overlap.add(Stage::kPredict, "a", {}, {"disks.position"}, nop);
  overlap.add(Stage::kPredict, "b", {"disks.x"}, {}, nop);
  EXPECT_THROW(overlap.build(&catalog), std::logic_error);
  StepGraph fine;
  fine.add(Stage::kPredict, "a", {}, {"disks.position"}, nop);
  fine.add(Stage::kPredict, "b", {"disks.vx"}, {}, nop);
  EXPECT_NO_THROW(fine.build(&catalog));
}

TEST(StepGraph, TaskExceptionsSurfaceAtRun) {
  StepGraph g;
  g.add(Stage::kForces, "boom", {}, {}, [](const StepContext&) { throw NumericalStop("nan"); });
  g.build();
  EXPECT_THROW(g.run({}), NumericalStop);
}

TEST(CaseReader, ReportsUnknownKeysWithTheAllowedOnes) {
  CaseReader r(nlohmann::json::parse(R"({"a": {"radius_mm": 3, "comment": "ok"}})"));
  auto a = r.root().object("a");
  EXPECT_EQ(a.number_or("radius_m", 1.0, positive()), 1.0);
  try {
    r.check_all_read();
    FAIL() << "unknown key accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("a.radius_mm: unknown key"), std::string::npos) << msg;
    EXPECT_NE(msg.find("did you mean \"radius_m\""), std::string::npos) << msg;
  }
}

TEST(CaseReader, RangesAndTypesNameThePathAndValue) {
  CaseReader r(nlohmann::json::parse(R"({"m": {"k": -2, "s": "x", "n": [1, 2]}})"));
  auto m = r.root().object("m");
  EXPECT_THROW(m.number("k", positive()), InputError);
  try {
    m.number("k", positive());
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "m.k: must be > 0, got -2");
  }
  EXPECT_THROW(m.number("s", any_number()), InputError);
  EXPECT_THROW(m.numbers("n", 3, any_number()), InputError);
  EXPECT_THROW(m.number("absent", any_number()), InputError);
  EXPECT_THROW(m.choice("s", {"a", "b"}), InputError);
}

TEST(CaseReader, OverridesSetNestedKeysAsJson) {
  nlohmann::json doc = nlohmann::json::parse(R"({"a": {"b": 1, "l": [{"c": 2}]}})");
  apply_override(doc, "a.b=2.5");
  apply_override(doc, "a.l.0.c=[1,2]");
  apply_override(doc, "a.name=granite");
  EXPECT_EQ(doc["a"]["b"], 2.5);
  EXPECT_EQ(doc["a"]["l"][0]["c"], nlohmann::json::parse("[1,2]"));
  EXPECT_EQ(doc["a"]["name"], "granite");
  EXPECT_THROW(apply_override(doc, "a.l.5.c=1"), InputError);
  EXPECT_THROW(apply_override(doc, "justakey"), InputError);
}
