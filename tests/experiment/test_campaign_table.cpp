// The campaign records CSV that the command-line tool and the server both write: one line per
// run, empty cells for what a run does not have, the error quoted as RFC 4180 says.

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "experiment/campaign_table.h"

namespace subfdc::experiment {
namespace {

TEST(CampaignTable, RecordsCsvHasOneLinePerRun) {
  CampaignRun run;
  run.index = 3;
  run.fault_kind = sim::FaultKind::kRudderJam;
  run.fault_time_s = 250;
  run.n_var = 2;
  run.n_obsv = 17;
  run.alpha = 0.05;
  run.record = detect::MakeRunRecord(250.0, "rudder_jam", 252.0, "rudder_jam", 1000.0);
  CampaignRun early = run;
  early.index = 4;
  early.record = detect::MakeRunRecord(250.0, "rudder_jam", 249.5, "rudder_jam", 1000.0);
  CampaignRun failed = run;
  failed.index = 5;
  failed.n_var = 0;
  failed.error = "integration failed, at t = 3";
  std::ostringstream out;
  WriteCampaignRecordsCsv(out, {run, early, failed});
  const std::string csv = out.str();
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "index,fault_kind,fault_time_s,n_var,n_obsv,alpha,noise_seed,detection_time_s,"
            "detected_class,reported_detection_time_s,delay_s,outcome,error");
  EXPECT_NE(csv.find("\n3,rudder_jam,250,2,17,0.05,,252,rudder_jam,252,2,correct,\n"),
            std::string::npos)
      << csv;
  // A premature detection keeps its negative delay (the sweep figure draws it below zero).
  EXPECT_NE(csv.find("\n4,rudder_jam,250,2,17,0.05,,249.5,rudder_jam,249.5,-0.5,premature,\n"),
            std::string::npos)
      << csv;
  // No n_var with parallel analysis; a failed run has no record and its error is quoted.
  EXPECT_NE(csv.find("\n5,rudder_jam,250,,17,0.05,,,,,,error,\"integration failed, at t = 3\"\n"),
            std::string::npos)
      << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
}

TEST(CampaignTable, EveryLineOfARecoveryCampaignHasEveryColumn) {
  CampaignRun flown;
  flown.fault_kind = sim::FaultKind::kSternPlaneJam;
  flown.fault_time_s = 250;
  flown.record = detect::MakeRunRecord(250.0, "stern_plane_jam", 251.0, "stern_plane_jam", 1000.0);
  flown.recovery.emplace();
  flown.recovery->switch_t_s = 251.0;
  flown.recovery->controller = "stern_plane_jam";
  CampaignRun failed = flown;
  failed.index = 1;
  failed.error = "integration failed";
  CampaignRun without = flown;  // A run of the campaign that has no section.
  without.index = 2;
  without.recovery.reset();
  std::ostringstream out;
  WriteCampaignRecordsCsv(out, {flown, failed, without});
  std::istringstream lines(out.str());
  std::vector<long> commas;
  for (std::string line; std::getline(lines, line);) {
    commas.push_back(std::count(line.begin(), line.end(), ','));
  }
  ASSERT_EQ(commas.size(), 4u);
  EXPECT_EQ(commas[0], 12 + 13);  // 13 columns of the record, 13 of the recovery section.
  for (const long c : commas) EXPECT_EQ(c, commas[0]);
}

}  // namespace
}  // namespace subfdc::experiment
