#pragma once
// Where a domain field lives on the wire. The libraries' Validate functions throw FieldError with
// the field's path in their own (SI) names, {"scenario", "faults", 3, "angle_rad"}; the tables in
// field_routes.cpp map each such path to the JSON pointer of the field a client sent,
// "/scenario/faults/3/angle_deg". One table per document family, and no message text is read.

#include <string>
#include <string_view>
#include <vector>

#include "api/problem.h"
#include "validation/field_error.h"

namespace subfdc::api {

/// `domain` is a path in FieldPath::Text("#") form ("scenario.faults[#].angle_rad"); `pointer`
/// is the JSON pointer it maps to, each "#" taking the path's next index in order.
struct FieldRoute {
  std::string_view domain;
  std::string_view pointer;
};

/// Routes of a RunRequest's paths ({"scenario", ...}, {"detector", ...}) into a run request
/// document. A monitor request's detector uses the "detector." routes: DetectorConfig's own paths
/// under {"detector"} (its groups name their "columns"; a run request's groups their "variables").
const std::vector<FieldRoute>& RunRequestRoutes();
/// Routes of CalibrationSettings' paths into its document object ("calibration" of a request,
/// "settings" of a calibration model).
const std::vector<FieldRoute>& CalibrationSettingsRoutes();
/// Routes of EvaluationSettings' paths into an evaluation request's "evaluation" object.
const std::vector<FieldRoute>& EvaluationSettingsRoutes();

/// `base` followed by the pointer of the longest route whose domain pattern is a prefix of `path`
/// (whole steps: "faults" is not a prefix of "faults_s"); `base` alone when none is. The rest of
/// the path past the route is dropped: a route names the finest field the wire has.
std::string WirePointer(const FieldPath& path, const std::vector<FieldRoute>& routes,
                        const std::string& base);

/// The problem a FieldError reports: its pointer by WirePointer, its message as the rule.
FieldProblem ProblemOf(const FieldError& error, const std::vector<FieldRoute>& routes,
                       const std::string& base);

}  // namespace subfdc::api
