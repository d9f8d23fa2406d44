#include "fem/step_controller.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "fem/solver.h"

namespace cosim::fem {

std::string FormatDuration(double s) {
  char b[64];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60) std::snprintf(b, sizeof b, "%.1f s", s);
  else if (s < 3600) std::snprintf(b, sizeof b, "%d min %02d s", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else std::snprintf(b, sizeof b, "%d h %02d min", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  return b;
}

RunResult StepController::Run(Solver& solver, State* state, const InputsAt& inputs,
                              const StepObserver& observer, std::ostream* progress,
                              const RunCheckpointing* ck) const {
  const StepControl& ctl = control_;
  const auto wall0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); };
  RunResult res;
  double dt = ctl.dt;
  if (ck && ck->resume) {
    res = ck->resume_totals;
    res.completed = false;
    res.reason.clear();
    dt = ck->resume_dt;
  }
  const double wall_before = res.wall_seconds;
  std::vector<double> must = ctl.must_points;
  must.push_back(ctl.end_time);
  std::sort(must.begin(), must.end());
  const double t_start = state->time;
  const double eps = 1e-12 * std::max(1.0, ctl.end_time);
  while (state->time < ctl.end_time - eps) {
    double next_must = ctl.end_time;
    for (double m : must)
      if (m > state->time + eps) {
        next_must = m;
        break;
      }
    const double dt_try = std::min({dt, ctl.dt_max, next_must - state->time});
    const StepInputs in = inputs ? inputs(state->time + dt_try) : StepInputs{};
    StepReport rep = solver.Step(state, dt_try, in);
    res.iterations += static_cast<int>(rep.residual_history.size()) - 1;
    res.factorizations += rep.factorizations;
    res.linear_iterations += rep.linear_iterations;
    res.assemble_seconds += rep.assemble_seconds;
    res.factor_seconds += rep.factor_seconds;
    res.solve_seconds += rep.solve_seconds;
    res.analyze_seconds += rep.analyze_seconds;
    if (rep.converged) {
      ++res.steps;
      if (progress) {
        const double done = (rep.time - t_start) / std::max(ctl.end_time - t_start, 1e-300);
        const double wall = elapsed();
        const double eta = done > 0 ? wall * (1 - done) / done : NAN;
        char line[400];
        std::snprintf(line, sizeof line,
                      "step %d  t = %.6g s (%.0f %%)  dt = %.3g  iterations %d, factorisations %d  "
                      "residual %.3g N  (%s%s)  elapsed %s  ETA %s\n",
                      res.steps, rep.time, 100 * done, dt_try, rep.iterations, rep.factorizations,
                      rep.residual_history.back(), rep.linear_method.c_str(),
                      rep.newton_fallback ? ", full Newton fallback" : "",
                      FormatDuration(wall).c_str(), FormatDuration(eta).c_str());
        *progress << line;
        progress->flush();
      }
      if (observer) observer(*state, rep);
      // Each augmented-Lagrangian pass is a new (warm-started) Newton solve:
      // a step is easy if it averaged at most easy_iterations per pass.
      if (rep.iterations <= ctl.easy_iterations * (1 + rep.augmentations) && dt_try >= dt * (1 - 1e-9))
        dt = std::min(dt * ctl.growth, ctl.dt_max);
      if (ck && ck->every > 0 && ck->save && res.steps % ck->every == 0 && state->time < ctl.end_time - eps) {
        res.wall_seconds = wall_before + elapsed();
        ck->save(*state, res, dt);
      }
    } else {
      ++res.failed_attempts;
      res.last_failure = rep;
      dt = dt_try * ctl.cutback;
      if (progress) {
        *progress << "step failed at t = " << rep.time << ": " << rep.reason << "; cutting dt to "
                  << dt << "\n";
        progress->flush();
      }
      if (dt < ctl.dt_min) {
        res.reason = "time step fell below dt_min = " + std::to_string(ctl.dt_min) +
                     " at t = " + std::to_string(state->time) + "; last failure: " + rep.reason;
        res.final_time = state->time;
        res.wall_seconds = wall_before + elapsed();
        return res;
      }
    }
  }
  res.completed = true;
  res.final_time = state->time;
  res.wall_seconds = wall_before + elapsed();
  return res;
}

}  // namespace cosim::fem
