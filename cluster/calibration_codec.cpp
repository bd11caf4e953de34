#include "cluster/calibration_codec.h"

#include <stdexcept>

#include "cluster/byte_codec.h"

namespace subfdc::cluster {

namespace {

void PutWhitening(ByteWriter& w, const detect::ResidualWhitening& whitening) {
  w.Put<std::int32_t>(whitening.segment_samples());
  w.Put<std::uint64_t>(whitening.segments().size());
  for (const auto& s : whitening.segments()) {
    w.PutVector(s.mean);
    w.PutMatrix(s.static_whitener);
    w.PutVector(s.intercept);
    w.PutMatrix(s.transition);
    w.PutMatrix(s.innovation_whitener);
  }
}

detect::ResidualWhitening GetWhitening(ByteReader& r) {
  const auto segment_samples = r.Get<std::int32_t>();
  // A segment takes at least five sizes of 8 bytes.
  const auto count = r.GetCount(40);
  if (count == 0) return {};
  std::vector<detect::ResidualWhitening::Segment> segments(static_cast<std::size_t>(count));
  for (auto& s : segments) {
    s.mean = r.GetVector();
    s.static_whitener = r.GetMatrix();
    s.intercept = r.GetVector();
    s.transition = r.GetMatrix();
    s.innovation_whitener = r.GetMatrix();
  }
  try {
    return detect::ResidualWhitening(segment_samples, std::move(segments));
  } catch (const std::invalid_argument& e) {
    r.Fail(e.what());
  }
}

}  // namespace

void AppendCalibrationRun(std::string& bytes, std::size_t index,
                          const experiment::CalibrationRunData& data) {
  ByteWriter w;
  w.Put<std::uint64_t>(index);
  for (const auto& residual : data.residual) w.PutMatrix(residual);
  for (double sum : data.jitter_sum_sq) w.Put<double>(sum);
  w.Put<double>(data.jitter_samples);
  w.PutVector(Eigen::Map<const Eigen::VectorXd>(data.maxima.data(),
                                                static_cast<Eigen::Index>(data.maxima.size())));
  bytes += w.Take();
}

void ForEachCalibrationRun(
    std::string_view bytes,
    const std::function<void(std::size_t, experiment::CalibrationRunData&&)>& on_run) {
  ByteReader r(bytes, "calibration runs");
  while (!r.AtEnd()) {
    const auto index = static_cast<std::size_t>(r.Get<std::uint64_t>());
    experiment::CalibrationRunData data;
    for (auto& residual : data.residual) residual = r.GetMatrix();
    for (double& sum : data.jitter_sum_sq) sum = r.Get<double>();
    data.jitter_samples = r.Get<double>();
    const Eigen::VectorXd maxima = r.GetVector();
    data.maxima.assign(maxima.data(), maxima.data() + maxima.size());
    on_run(index, std::move(data));
  }
}

std::string EncodeCalibrationFits(const experiment::Calibration& calibration) {
  ByteWriter w;
  for (int s = 0; s < experiment::kResidualSourceCount; ++s) {
    PutWhitening(w, calibration.whitening[s]);
    const auto& effects = calibration.run_effects[s];
    w.Put<std::uint8_t>(effects ? 1 : 0);
    if (effects) {
      w.Put<std::int32_t>(effects->segment_samples);
      w.Put<std::int32_t>(effects->channels);
      w.PutMatrix(effects->mean);
      w.PutMatrix(effects->scale);
      w.PutMatrix(effects->directions);
      w.PutVector(effects->variances);
      w.PutVector(effects->leftover);
    }
    PutWhitening(w, calibration.corrected_whitening[s]);
  }
  for (double angle : calibration.noise_equivalent_angle_rad) w.Put<double>(angle);
  w.Put<std::uint64_t>(calibration.methods.size());
  for (const auto& m : calibration.methods) {
    w.PutVector(Eigen::Map<const Eigen::VectorXd>(m.maxima.data(),
                                                  static_cast<Eigen::Index>(m.maxima.size())));
    w.Put<double>(m.fit.location);
    w.Put<double>(m.fit.scale);
    w.Put<double>(m.threshold);
  }
  return w.Take();
}

void DecodeCalibrationFits(std::string_view bytes, experiment::Calibration& calibration) {
  ByteReader r(bytes, "calibration fits");
  for (int s = 0; s < experiment::kResidualSourceCount; ++s) {
    calibration.whitening[s] = GetWhitening(r);
    calibration.run_effects[s].reset();
    if (r.Flag()) {
      detect::RunEffectModel& effects = calibration.run_effects[s].emplace();
      effects.segment_samples = r.Get<std::int32_t>();
      effects.channels = r.Get<std::int32_t>();
      effects.mean = r.GetMatrix();
      effects.scale = r.GetMatrix();
      effects.directions = r.GetMatrix();
      effects.variances = r.GetVector();
      effects.leftover = r.GetVector();
    }
    calibration.corrected_whitening[s] = GetWhitening(r);
  }
  for (double& angle : calibration.noise_equivalent_angle_rad) angle = r.Get<double>();
  const auto methods = r.Get<std::uint64_t>();
  if (methods != calibration.methods.size()) {
    r.Fail(std::to_string(methods) + " methods, expected " +
           std::to_string(calibration.methods.size()));
  }
  for (auto& m : calibration.methods) {
    const Eigen::VectorXd maxima = r.GetVector();
    m.maxima.assign(maxima.data(), maxima.data() + maxima.size());
    m.fit.location = r.Get<double>();
    m.fit.scale = r.Get<double>();
    m.threshold = r.Get<double>();
  }
  if (!r.AtEnd()) r.Fail("bytes after the fits");
}

std::string EncodeEvaluationShare(const experiment::Evaluation& share) {
  ByteWriter w;
  w.Put<std::uint64_t>(share.runs.size());
  for (const auto& run : share.runs) {
    w.Put<std::uint64_t>(run.seed);
    w.PutOptional(run.kind ? std::optional<std::uint8_t>(static_cast<std::uint8_t>(*run.kind))
                           : std::nullopt);
    w.PutOptional(run.fault_time_s);
    w.Put<std::uint8_t>(run.undetectable ? 1 : 0);
    w.Put<double>(run.jam_angle_rad);
    w.Put<double>(run.healthy_departure_rad);
    for (double snr : run.signature_snr) w.Put<double>(snr);
    w.Put<std::uint32_t>(static_cast<std::uint32_t>(run.verdicts.size()));
    for (const auto& v : run.verdicts) PutVerdict(w, v);
    w.Put<std::uint32_t>(static_cast<std::uint32_t>(run.curve_alarm_s.size()));
    for (const auto& curve : run.curve_alarm_s) {
      for (const auto& alarm : curve) w.PutOptional(alarm);
    }
  }
  w.Put<std::int64_t>(share.paper_blocks.blocks);
  w.Put<std::uint64_t>(share.paper_blocks.exceeded.size());
  for (long exceeded : share.paper_blocks.exceeded) w.Put<std::int64_t>(exceeded);
  return w.Take();
}

experiment::Evaluation DecodeEvaluationShare(std::string_view bytes) {
  ByteReader r(bytes, "evaluation share");
  experiment::Evaluation out;
  // A run takes at least 51 bytes.
  out.runs.resize(static_cast<std::size_t>(r.GetCount(51)));
  for (auto& run : out.runs) {
    run.seed = r.Get<std::uint64_t>();
    if (const auto kind = r.GetOptional<std::uint8_t>()) run.kind = GetFaultKind(r, *kind);
    run.fault_time_s = r.GetOptional<double>();
    run.undetectable = r.Flag();
    run.jam_angle_rad = r.Get<double>();
    run.healthy_departure_rad = r.Get<double>();
    for (double& snr : run.signature_snr) snr = r.Get<double>();
    const auto verdicts = r.Get<std::uint32_t>();
    if (verdicts > r.size()) r.Fail("verdict count " + std::to_string(verdicts));
    for (std::uint32_t v = 0; v < verdicts; ++v) run.verdicts.push_back(GetVerdict(r));
    const auto curves = r.Get<std::uint32_t>();
    if (curves > r.size()) r.Fail("curve count " + std::to_string(curves));
    run.curve_alarm_s.resize(curves);
    for (auto& curve : run.curve_alarm_s) {
      for (auto& alarm : curve) alarm = r.GetOptional<double>();
    }
  }
  out.paper_blocks.blocks = static_cast<long>(r.Get<std::int64_t>());
  out.paper_blocks.exceeded.resize(static_cast<std::size_t>(r.GetCount(8)));
  for (long& exceeded : out.paper_blocks.exceeded) {
    exceeded = static_cast<long>(r.Get<std::int64_t>());
  }
  if (!r.AtEnd()) r.Fail("bytes after the share");
  return out;
}

}  // namespace subfdc::cluster
