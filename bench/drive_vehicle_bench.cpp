// Google Benchmark for the drive family's vehicle dynamics: one env step (5 physics sub-steps) of
// 30 vehicles, the intersection scenario's agent count, for each model. Items are vehicle-steps.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>

#include "covey/envs/drive/vehicle.h"

namespace {

constexpr int kDriveVehicles = 30;
constexpr int kDriveActionBatches = 8;

struct DriveVehicleActions {
  std::array<std::array<float, 2 * kDriveVehicles>, kDriveActionBatches> batches{};
};

// Steering anywhere in [-1, 1], throttle mostly forward ([-0.25, 1]) so the cars keep moving.
DriveVehicleActions drive_vehicle_actions() {
  DriveVehicleActions a;
  uint64_t x = 7;
  auto uniform = [&x] {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<float>(static_cast<double>(x >> 11) / 9007199254740992.0);
  };
  for (auto& batch : a.batches) {
    for (int v = 0; v < kDriveVehicles; ++v) {
      batch[2 * v] = 2.0f * uniform() - 1.0f;
      batch[2 * v + 1] = 1.25f * uniform() - 0.25f;
    }
  }
  return a;
}

void drive_vehicle_step(benchmark::State& state, covey::drive::VehicleModel model) {
  const auto params =
      covey::drive::vehicle_params(covey::drive::MetaDriveVersion::kMetaDriveHead, model);
  const DriveVehicleActions actions = drive_vehicle_actions();
  std::array<covey::drive::VehicleState, kDriveVehicles> cars{};
  for (int v = 0; v < kDriveVehicles; ++v) {
    cars[v].forward_speed = 10.0;
    cars[v].y = 4.0 * v;
  }
  int64_t i = 0;
  for (auto _ : state) {
    const auto& batch = actions.batches[i % kDriveActionBatches];
    for (int v = 0; v < kDriveVehicles; ++v) {
      covey::drive::step(params, cars[v], batch[2 * v], batch[2 * v + 1]);
    }
    benchmark::DoNotOptimize(cars.data());
    benchmark::ClobberMemory();
    ++i;
  }
  state.SetItemsProcessed(state.iterations() * kDriveVehicles);
}

BENCHMARK_CAPTURE(drive_vehicle_step, kinematic, covey::drive::VehicleModel::kKinematic);
BENCHMARK_CAPTURE(drive_vehicle_step, dynamic, covey::drive::VehicleModel::kDynamic);

}  // namespace
