// Google Benchmark programs for the drive family's collision geometry and sensors, on synthetic
// scenes shaped like MetaDrive's MARL maps: 30 vehicles on the four arms of a 150 m intersection,
// 40 on a roundabout's ring and its arms, 20 on a bottleneck road with its lane lines.
//
// lidar_*: one vehicle's 72-beam lidar (grid query + scan), cycling over the vehicles; the brute
// force (every beam at every vehicle) is the baseline of the same run. The s_per_beam counter is
// the time per beam cast (shown with an SI prefix: "10n" is 10 ns); nearby, the other vehicles
// within the query radius per scan.
// step_*: what one env step needs of this code: 5 physics sub-steps, each moving the vehicles and
// rebuilding the grid and listing the overlapping pairs, then every vehicle's lidar.
// contacts_substep: one sub-step's grid rebuild and overlap pairs alone.
// detectors_bottleneck: every vehicle's side and lane-line detectors against the lane-line boxes.
#include <benchmark/benchmark.h>

#include <numbers>
#include <vector>

#include "covey/core/random.h"
#include "covey/envs/drive/contacts.h"
#include "covey/envs/drive/distance_detector.h"
#include "covey/envs/drive/lidar.h"
#include "covey/envs/drive/spatial_grid.h"

namespace {

using covey::drive::OrientedRect;
using covey::drive::Vec2;
namespace drive = covey::drive;

constexpr double kPi = std::numbers::pi;
constexpr double kHalfLength = 4.515 / 2;
constexpr double kHalfWidth = 1.852 / 2;
constexpr int kSubSteps = 5;
constexpr double kSubStepMove = 0.2;  // metres per 0.02 s sub-step, about 36 km/h

OrientedRect car(Vec2 c, double heading) {
  return OrientedRect::from_heading(c, heading, kHalfLength, kHalfWidth);
}

// Adds `c` unless it would overlap a car already placed (the scene starts crash-free).
bool place(std::vector<OrientedRect>& cars, const OrientedRect& c) {
  for (const auto& other : cars) {
    if (drive::overlap(other, c)) return false;
  }
  cars.push_back(c);
  return true;
}

// On one of four arms (3 lanes each way, 3.5 m wide) of a junction, 8 to 75 m from its centre.
OrientedRect on_an_arm(covey::FastRandom& random, double inner) {
  const double arm = kPi / 2 * static_cast<double>(random.integer_below(4));
  const double along = random.uniform(inner, 75.0);
  const int lane = static_cast<int>(random.integer_below(6)) - 3;  // -3..2
  const double lateral = (lane + 0.5) * 3.5;
  const Vec2 u = drive::unit_vector(arm);
  const Vec2 c = along * u + lateral * drive::perp(u);
  // Lanes left of the arm's axis run inbound, right ones outbound.
  return car(c, lane >= 0 ? arm + kPi : arm);
}

std::vector<OrientedRect> intersection_scene(uint64_t seed) {
  covey::FastRandom random(seed);
  std::vector<OrientedRect> cars;
  while (cars.size() < 30) {
    if (random.next_double() < 0.15) {
      // Turning inside the junction box.
      place(cars,
            car({random.uniform(-10, 10), random.uniform(-10, 10)}, random.uniform(-kPi, kPi)));
    } else {
      place(cars, on_an_arm(random, 12.0));
    }
  }
  return cars;
}

std::vector<OrientedRect> roundabout_scene(uint64_t seed) {
  covey::FastRandom random(seed);
  std::vector<OrientedRect> cars;
  while (cars.size() < 40) {
    if (random.next_double() < 0.6) {
      // On the ring's lanes, driving counter-clockwise.
      const double phase = random.uniform(-kPi, kPi);
      const double radius = random.uniform(22.0, 33.0);
      place(cars, car(radius * drive::unit_vector(phase), phase + kPi / 2));
    } else {
      place(cars, on_an_arm(random, 40.0));
    }
  }
  return cars;
}

std::vector<OrientedRect> scene(int kind, uint64_t seed) {
  return kind == 0 ? intersection_scene(seed) : roundabout_scene(seed);
}

drive::VehicleGrid map_grid() {
  return drive::VehicleGrid({{-100.0, -100.0}, {100.0, 100.0}}, 10.0, 64);
}

void lidar_one_vehicle(benchmark::State& state, int kind, bool brute_force) {
  const std::vector<OrientedRect> cars = scene(kind, 7);
  const drive::Lidar lidar(drive::vehicle_lidar_fan(drive::kHeadBeamTurn));
  drive::VehicleGrid grid = map_grid();
  grid.rebuild(cars);
  std::vector<int32_t> candidates(64);
  std::vector<double> out(lidar.beams());
  const double radius = lidar.query_radius(grid.max_bounding_radius());
  int32_t ego = 0;
  int64_t seen = 0;
  for (auto _ : state) {
    const OrientedRect& e = cars[ego];
    if (brute_force) {
      lidar.scan_brute_force(e.centre, e.axis, cars, ego, out.data());
    } else {
      const int n = grid.query_within(e.centre, radius, candidates.data(), 64);
      lidar.scan(e.centre, e.axis, cars, std::span(candidates).first(n), ego, out.data());
      seen += n - 1;
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    ego = (ego + 1) % static_cast<int32_t>(cars.size());
  }
  const double beams = static_cast<double>(state.iterations()) * lidar.beams();
  state.SetItemsProcessed(static_cast<int64_t>(beams));
  state.counters["s_per_beam"] =
      benchmark::Counter(beams, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  // Other vehicles within the lidar's query radius, per scan.
  if (!brute_force) {
    state.counters["nearby"] =
        benchmark::Counter(static_cast<double>(seen), benchmark::Counter::kAvgIterations);
  }
}

void step(benchmark::State& state, int kind, bool brute_force) {
  const std::vector<OrientedRect> start = scene(kind, 7);
  std::vector<OrientedRect> cars = start;
  const drive::Lidar lidar(drive::vehicle_lidar_fan(drive::kHeadBeamTurn));
  drive::VehicleGrid grid = map_grid();
  const int n = static_cast<int>(cars.size());
  std::vector<int32_t> candidates(64);
  std::vector<drive::RectPair> pairs(n * (n - 1) / 2);
  std::vector<double> out(static_cast<size_t>(n) * lidar.beams());
  int64_t contacts = 0;
  int64_t steps = 0;
  for (auto _ : state) {
    // Every 50 steps (10 m of driving) the vehicles go back to their start.
    if (steps++ % 50 == 0) cars = start;
    for (int s = 0; s < kSubSteps; ++s) {
      for (auto& c : cars) c.centre = c.centre + kSubStepMove * c.axis;
      if (brute_force) {
        contacts += drive::overlapping_pairs_brute_force(cars, {}, pairs.data(),
                                                         static_cast<int>(pairs.size()));
      } else {
        grid.rebuild(cars);
        contacts +=
            drive::overlapping_pairs(grid, cars, pairs.data(), static_cast<int>(pairs.size()));
      }
    }
    for (int32_t ego = 0; ego < n; ++ego) {
      double* o = out.data() + static_cast<size_t>(ego) * lidar.beams();
      if (brute_force) {
        lidar.scan_brute_force(cars[ego].centre, cars[ego].axis, cars, ego, o);
      } else {
        lidar.scan(grid, cars, ego, candidates, o);
      }
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  benchmark::DoNotOptimize(contacts);
  state.SetItemsProcessed(state.iterations());
  const double beams = static_cast<double>(state.iterations()) * n * lidar.beams();
  state.counters["s_per_beam"] =
      benchmark::Counter(beams, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// One sub-step's contact test alone: rebuild the grid, list the overlapping pairs.
void contacts_substep(benchmark::State& state, int kind) {
  const std::vector<OrientedRect> cars = scene(kind, 13);
  drive::VehicleGrid grid = map_grid();
  std::vector<drive::RectPair> pairs(cars.size() * cars.size());
  for (auto _ : state) {
    grid.rebuild(cars);
    benchmark::DoNotOptimize(
        drive::overlapping_pairs(grid, cars, pairs.data(), static_cast<int>(pairs.size())));
  }
  state.SetItemsProcessed(state.iterations());
}

// A 300 m road along x with 4 lanes each way (3.5 m): yellow centre line, broken lines between
// lanes, white side lines, sidewalk pieces beyond them; continuous lines as 4 m chords, broken
// lines as 2 m dashes every 4 m.
drive::StaticBoxGrid bottleneck_lines() {
  std::vector<OrientedRect> boxes;
  std::vector<uint32_t> tags;
  const double t = 0.0375;
  for (double x = -150; x < 150; x += 4) {
    for (int line = -4; line <= 4; ++line) {
      const double y = line * 3.5;
      const bool side = line == -4 || line == 4;
      if (line == 0 || side) {
        boxes.push_back(drive::segment_box({x, y}, {x + 4, y}, t));
        tags.push_back(line == 0 ? drive::kYellowLineTag : drive::kWhiteLineTag);
      } else {
        boxes.push_back(drive::segment_box({x, y}, {x + 2, y}, t));
        tags.push_back(drive::kBrokenLineTag);
      }
      if (side) {
        const double out = y + (line > 0 ? 2.1 : -2.1);
        boxes.push_back(drive::segment_box({x, out}, {x + 4, out}, 1.5));
        tags.push_back(drive::kSidewalkTag);
      }
    }
  }
  return drive::StaticBoxGrid(std::move(boxes), std::move(tags), 10.0);
}

void detectors_bottleneck(benchmark::State& state) {
  const drive::StaticBoxGrid lines = bottleneck_lines();
  const drive::DistanceDetector side(drive::side_detector_fan(drive::kHeadBeamTurn),
                                     drive::kSideDetectorMask);
  const drive::DistanceDetector lane(drive::lane_line_detector_fan(drive::kHeadBeamTurn),
                                     drive::kLaneLineDetectorMask);
  covey::FastRandom random(3);
  std::vector<OrientedRect> cars;
  for (int i = 0; i < 20; ++i) {
    const int lane_index = static_cast<int>(random.integer_below(8)) - 4;
    cars.push_back(
        car({random.uniform(-100, 100), (lane_index + 0.5) * 3.5 + random.uniform(-0.5, 0.5)},
            (lane_index >= 0 ? 0.0 : kPi) + random.uniform(-0.2, 0.2)));
  }
  double out[8];
  for (auto _ : state) {
    for (const auto& c : cars) {
      side.detect(lines, c.centre, c.axis, out);
      lane.detect(lines, c.centre, c.axis, out + 4);
      benchmark::DoNotOptimize(out);
    }
    benchmark::ClobberMemory();
  }
  const double beams = static_cast<double>(state.iterations()) * 20 * 8;
  state.SetItemsProcessed(state.iterations());
  state.counters["s_per_beam"] =
      benchmark::Counter(beams, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK_CAPTURE(lidar_one_vehicle, intersection30, 0, false);
BENCHMARK_CAPTURE(lidar_one_vehicle, intersection30_brute_force, 0, true);
BENCHMARK_CAPTURE(lidar_one_vehicle, roundabout40, 1, false);
BENCHMARK_CAPTURE(lidar_one_vehicle, roundabout40_brute_force, 1, true);
BENCHMARK_CAPTURE(step, intersection30, 0, false);
BENCHMARK_CAPTURE(step, intersection30_brute_force, 0, true);
BENCHMARK_CAPTURE(step, roundabout40, 1, false);
BENCHMARK_CAPTURE(step, roundabout40_brute_force, 1, true);
BENCHMARK_CAPTURE(contacts_substep, intersection30, 0);
BENCHMARK_CAPTURE(contacts_substep, roundabout40, 1);
BENCHMARK(detectors_bottleneck);

}  // namespace
