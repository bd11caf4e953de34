// Requests that keep a worker busy for seconds, for tests that must act while a job is still
// running (cancel it, fill the queue, stop the server). The default integrator finishes a
// 20,000 s run in under a second, so these pick CVODE BDF at a relative tolerance of 1e-12:
// the same maneuver, some 10x the work, and a run that takes seconds on any machine this
// suite runs on.
export const slowIntegrator = { method: 'bdf', relative_tolerance: 1e-12 };

// A run of durationS seconds with a stern plane jam at faultS, integrated slowly.
export function slowRun(durationS = 20000, faultS = 19000) {
  return {
    scenario: {
      maneuver: { duration_s: durationS },
      faults: [{ kind: 'stern_plane_jam', time_s: faultS }],
      integrator: slowIntegrator,
    },
  };
}
