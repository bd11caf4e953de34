// A run whose basis is read from a record (sim/basis_record.h) is the run that simulates it, bit
// for bit, whatever acts on the real vehicle; and a record serves exactly the scenarios with its
// basis.

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>

#include "sim/basis_record.h"
#include "sim/twin_simulation.h"

namespace subfdc::sim {
namespace {

bool SameBits(const VehicleSample& a, const VehicleSample& b) {
  return a.measured == b.measured && a.true_measured == b.true_measured && a.nu == b.nu &&
         a.eta == b.eta && a.commanded_rad == b.commanded_rad && a.applied_rad == b.applied_rad;
}

// Every sample of both vehicles, and the recovery switch, with and without the record.
void ExpectTheSameRun(const Scenario& scenario, const std::shared_ptr<const BasisRecord>& record,
                      std::optional<FaultKind> recovery_diagnosis = std::nullopt) {
  TwinSimulation simulated(scenario);
  TwinSimulation read(scenario, record);
  if (recovery_diagnosis) {
    simulated.ScheduleRecovery(*recovery_diagnosis, 120.0);
    read.ScheduleRecovery(*recovery_diagnosis, 120.0);
  }
  ASSERT_EQ(simulated.sample_count(), read.sample_count());
  while (!simulated.done()) {
    const Sample a = simulated.Step();
    const Sample b = read.Step();
    ASSERT_EQ(a.t_s, b.t_s);
    ASSERT_TRUE(a.reference == b.reference) << "sample " << a.index;
    ASSERT_TRUE(SameBits(a.basis, b.basis)) << "sample " << a.index;
    ASSERT_TRUE(SameBits(a.real, b.real)) << "sample " << a.index;
  }
  EXPECT_EQ(simulated.recovery_switch_t_s(), read.recovery_switch_t_s());
  EXPECT_EQ(read.basis_samples_simulated(), 0u);  // Every basis sample came from the record.
  EXPECT_EQ(simulated.basis_samples_simulated(), simulated.sample_count());
}

Scenario Short(Scenario s, double dt = 0.125) {
  s.maneuver.duration_s = 300.0;
  s.sample_time_s = dt;
  return s;
}

// One record of the paper scenario serves jams between samples, on a sample, at 0 s, two jams,
// none, the paper's depth noise with two seeds, coefficient mismatch, and a recovery at another
// speed; and for dt = 0.1 a jam an ulp below a sample's start.
TEST(BasisRecord, ARunReadingTheRecordIsTheRunSimulatingItBitForBit) {
  const Scenario paper = Short(PaperScenario());
  const auto record = std::make_shared<const BasisRecord>(RecordBasis(paper));
  std::vector<Scenario> cases;
  for (const std::vector<Fault>& faults :
       std::vector<std::vector<Fault>>{{{FaultKind::kSternPlaneJam, 250.06, std::nullopt}},
                                       {{FaultKind::kRudderJam, 125.0, std::nullopt}},
                                       {{FaultKind::kSternPlaneJam, 0.0, 3.0 * kDegToRad}},
                                       {{FaultKind::kBowPlaneJam, 90.0, std::nullopt},
                                        {FaultKind::kRudderJam, 40.01, 2.0 * kDegToRad}},
                                       {}}) {
    Scenario s = paper;
    s.faults = faults;
    cases.push_back(s);
  }
  for (const std::uint64_t seed : {7u, 8u}) {
    Scenario s = paper;
    s.name = "noisy";
    s.noise = {{MeasuredVariable::kDepth, NoiseDistribution::kUniform, 0.224 * kFeetToMeters}};
    s.noise_seed = seed;
    s.faults = {{FaultKind::kSternPlaneJam, 100.0, std::nullopt}};
    cases.push_back(s);
  }
  Scenario mismatched = paper;
  mismatched.model_mismatch = RealisticScenario().model_mismatch;
  mismatched.faults = {{FaultKind::kRudderJam, 60.0, std::nullopt}};
  ASSERT_TRUE(mismatched.model_mismatch.active());
  cases.push_back(mismatched);
  for (const Scenario& s : cases) ExpectTheSameRun(s, record);

  Scenario recovering = paper;
  recovering.recovery.enabled = true;
  recovering.recovery.speed_after_m_s = 8.0 * kKnotsToMetersPerSecond;
  recovering.faults = {{FaultKind::kSternPlaneJam, 100.0, std::nullopt}};
  ExpectTheSameRun(recovering, record, FaultKind::kSternPlaneJam);
  recovering.recovery.speed_after_m_s.reset();
  ExpectTheSameRun(recovering, record, FaultKind::kRudderJam);

  Scenario tenth = Short(PaperScenario(), 0.1);
  ASSERT_LT(5 * 0.1 + 0.1, 6 * 0.1);
  tenth.faults = {{FaultKind::kSternPlaneJam, 5 * 0.1 + 0.1, 3.0 * kDegToRad}};
  ExpectTheSameRun(tenth, std::make_shared<const BasisRecord>(RecordBasis(tenth)));
}

TEST(BasisRecord, TheRealVehicleOnlyIsSimulatedWhenItRepeatsTheBasis) {
  Scenario s = Short(PaperScenario());
  s.faults = {{FaultKind::kSternPlaneJam, 250.0, std::nullopt}};
  const auto record = std::make_shared<const BasisRecord>(RecordBasis(s));
  TwinSimulation read(s, record);
  while (!read.done()) read.Step();
  // 250 s to 300 s at 0.125 s: 401 samples of the real loop, none of the basis.
  EXPECT_EQ(read.basis_samples_simulated(), 0u);
  EXPECT_EQ(read.real_samples_simulated(), 401u);
  EXPECT_EQ(record->samples.size(), 2401u);
  EXPECT_EQ(record->bytes(), BasisRecordBytes(s));
}

TEST(BasisRecord, ServesExactlyTheScenariosWithItsBasis) {
  const Scenario paper = Short(PaperScenario());
  const auto record = std::make_shared<const BasisRecord>(RecordBasis(paper));
  Scenario other_seed = paper;
  other_seed.noise_seed = 99;
  other_seed.name = "another name";
  EXPECT_NO_THROW(TwinSimulation(other_seed, record));
  Scenario deeper = paper;
  deeper.maneuver.depth_m.change += 1.0;
  EXPECT_THROW(TwinSimulation(deeper, record), std::invalid_argument);
  Scenario slower_sampling = paper;
  slower_sampling.sample_time_s = 0.25;
  EXPECT_THROW(TwinSimulation(slower_sampling, record), std::invalid_argument);
  Scenario tighter = paper;
  tighter.integrator.max_step_s /= 2.0;
  EXPECT_THROW(TwinSimulation(tighter, record), std::invalid_argument);
  EXPECT_TRUE(BasisScenario(other_seed) == BasisScenario(paper));
}

}  // namespace
}  // namespace subfdc::sim
