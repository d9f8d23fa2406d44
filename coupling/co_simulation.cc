#include "coupling/co_simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cosim::coupling {

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Eigen::Isometry3d Interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = qa.slerp(s, qb).toRotationMatrix();
  X.translation() = (1 - s) * a.translation() + s * b.translation();
  return X;
}

}  // namespace

// ---- sources ----

std::vector<Eigen::Isometry3d> FunctionPoses::MotionsAt(double t) {
  std::vector<Eigen::Isometry3d> m = f_(t);
  if (static_cast<int>(m.size()) != n_)
    throw std::runtime_error("pose source: " + std::to_string(m.size()) + " bone motions at t = " +
                             std::to_string(t) + " s, expected " + std::to_string(n_));
  return m;
}

SuppliedPoses::SuppliedPoses(int num_bones, double t0)
    : t_start_(t0), t_end_(t0), start_(num_bones, Eigen::Isometry3d::Identity()),
      end_(num_bones, Eigen::Isometry3d::Identity()) {}

void SuppliedPoses::Set(double t1, const std::vector<Eigen::Isometry3d>& motions) {
  if (motions.size() != end_.size())
    throw std::invalid_argument("supplied poses: " + std::to_string(motions.size()) + " motions for " +
                                std::to_string(end_.size()) + " bones");
  if (!(t1 > t_end_))
    throw std::invalid_argument("supplied poses: time " + std::to_string(t1) +
                                " s is not after the last one (" + std::to_string(t_end_) + " s)");
  for (size_t b = 0; b < motions.size(); ++b) {
    const Eigen::Matrix3d& R = motions[b].linear();
    if (!motions[b].matrix().allFinite() || std::abs(R.determinant() - 1) > 1e-6 ||
        (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6)
      throw std::invalid_argument("supplied poses: the motion of bone " + std::to_string(b) +
                                  " at t = " + std::to_string(t1) + " s is not a finite proper rotation");
  }
  start_ = end_;
  t_start_ = t_end_;
  end_ = motions;
  t_end_ = t1;
}

std::vector<Eigen::Isometry3d> SuppliedPoses::MotionsAt(double t) {
  const double span = t_end_ - t_start_;
  const double s = span > 0 ? std::clamp((t - t_start_) / span, 0.0, 1.0) : 1.0;
  std::vector<Eigen::Isometry3d> m(end_.size());
  for (size_t b = 0; b < m.size(); ++b) m[b] = Interpolate(start_[b], end_[b], s);
  return m;
}

std::vector<double> CvodeActivation::AdvanceTo(double t1) {
  // Every step restarts CVODE from the state at its start (a fresh BDF
  // history), so that a step retried after Restore, or resumed from a
  // checkpoint, repeats exactly what a step taken directly does.
  integrator_.Reset(integrator_.Time(), integrator_.States());
  integrator_.Advance(integrator_.Time(), t1);
  return integrator_.Activations();
}

std::vector<double> CvodeActivation::Snapshot() const {
  std::vector<double> s{integrator_.Time()};
  const std::vector<double> st = integrator_.States();
  s.insert(s.end(), st.begin(), st.end());
  return s;
}

void CvodeActivation::Restore(const std::vector<double>& s) {
  integrator_.Reset(s.at(0), std::vector<double>(s.begin() + 1, s.end()));
}

SuppliedActivation::SuppliedActivation(int num_muscles, double t0)
    : t_start_(t0), t_end_(t0), t_(t0), start_(num_muscles, 0.0), end_(num_muscles, 0.0) {}

void SuppliedActivation::Set(double t1, const std::vector<double>& a) {
  if (a.size() != end_.size())
    throw std::invalid_argument("supplied activations: " + std::to_string(a.size()) + " values for " +
                                std::to_string(end_.size()) + " muscles");
  if (!(t1 > t_end_))
    throw std::invalid_argument("supplied activations: time " + std::to_string(t1) +
                                " s is not after the last one (" + std::to_string(t_end_) + " s)");
  for (size_t m = 0; m < a.size(); ++m)
    if (!(a[m] >= 0 && a[m] <= 1))
      throw std::invalid_argument("supplied activations: muscle " + std::to_string(m) + " at t = " +
                                  std::to_string(t1) + " s has activation " + std::to_string(a[m]) +
                                  " (must be in [0, 1])");
  start_ = Current();
  t_start_ = t_;
  end_ = a;
  t_end_ = t1;
}

std::vector<double> SuppliedActivation::Current() const {
  const double span = t_end_ - t_start_;
  const double s = span > 0 ? std::clamp((t_ - t_start_) / span, 0.0, 1.0) : 1.0;
  std::vector<double> a(end_.size());
  for (size_t m = 0; m < a.size(); ++m) a[m] = (1 - s) * start_[m] + s * end_[m];
  return a;
}

std::vector<double> SuppliedActivation::AdvanceTo(double t1) {
  t_ = t1;
  return Current();
}

// The whole state (time, and the interval being interpolated), so that a
// checkpoint restores a run between two Set calls, not only a retried step.
std::vector<double> SuppliedActivation::Snapshot() const {
  std::vector<double> s{t_, t_start_, t_end_};
  s.insert(s.end(), start_.begin(), start_.end());
  s.insert(s.end(), end_.begin(), end_.end());
  return s;
}
void SuppliedActivation::Restore(const std::vector<double>& s) {
  const size_t n = end_.size();
  if (s.size() != 3 + 2 * n)
    throw std::invalid_argument("supplied activations: a snapshot of " + std::to_string(s.size()) +
                                " numbers does not fit " + std::to_string(n) + " muscles");
  t_ = s[0];
  t_start_ = s[1];
  t_end_ = s[2];
  start_.assign(s.begin() + 3, s.begin() + 3 + n);
  end_.assign(s.begin() + 3 + n, s.end());
}

// ---- the loop ----

CoSimulation::CoSimulation(fem::Solver* solver, fem::Contact* contact, std::vector<BoneChannel> bones,
                           std::vector<MuscleChannel> muscles, PoseSource* poses,
                           ActivationSource* activation, fem::State initial, CoSimOptions options)
    : solver_(solver), contact_(contact), bones_(std::move(bones)), muscles_(std::move(muscles)),
      poses_(poses), activation_src_(activation), options_(options), state_(std::move(initial)) {
  const fem::Model& model = solver_->model();
  const int n_rigid = static_cast<int>(model.rigid.size());
  const int n_regions = static_cast<int>(model.mesh.region_names.size());
  std::vector<int> owner(n_rigid, -1);
  for (size_t b = 0; b < bones_.size(); ++b) {
    for (int a : bones_[b].attachments) {
      if (a < 0 || a >= n_rigid)
        throw std::invalid_argument("bone '" + bones_[b].name + "': attachment index " +
                                    std::to_string(a) + " is not one of the model's " +
                                    std::to_string(n_rigid) + " rigid attachments");
      if (owner[a] >= 0)
        throw std::invalid_argument("attachment '" + model.rigid[a].name + "' belongs to bones '" +
                                    bones_[owner[a]].name + "' and '" + bones_[b].name + "'");
      owner[a] = static_cast<int>(b);
    }
    if (!bones_[b].surfaces.empty() && !contact_)
      throw std::invalid_argument("bone '" + bones_[b].name + "' has contact surfaces but there is no contact");
  }
  for (const MuscleChannel& m : muscles_)
    for (int r : m.regions)
      if (r < 0 || r >= n_regions)
        throw std::invalid_argument("muscle '" + m.name + "': region index " + std::to_string(r) +
                                    " is not one of the mesh's " + std::to_string(n_regions) + " regions");
  if (poses_ && poses_->NumBones() != static_cast<int>(bones_.size()))
    throw std::invalid_argument("pose source gives " + std::to_string(poses_->NumBones()) +
                                " bones, the loop has " + std::to_string(bones_.size()));
  if (activation_src_ && activation_src_->NumMuscles() != static_cast<int>(muscles_.size()))
    throw std::invalid_argument("activation source gives " + std::to_string(activation_src_->NumMuscles()) +
                                " muscles, the loop has " + std::to_string(muscles_.size()));
  motions_ = poses_ ? poses_->MotionsAt(state_.time)
                    : std::vector<Eigen::Isometry3d>(bones_.size(), Eigen::Isometry3d::Identity());
  activation_ = activation_src_ ? activation_src_->Current() : std::vector<double>(muscles_.size(), 0.0);
  ApplyMotions(motions_);
}

std::vector<double> CoSimulation::RegionActivation(const std::vector<double>& a) const {
  // NaN: regions no muscle drives keep the model's own curves (none: 0).
  std::vector<double> region(solver_->model().mesh.region_names.size(), std::nan(""));
  for (size_t m = 0; m < muscles_.size(); ++m)
    for (int r : muscles_[m].regions) region[r] = a.at(m);
  return region;
}

fem::StepInputs CoSimulation::ApplyMotions(const std::vector<Eigen::Isometry3d>& m) {
  fem::StepInputs in;
  const fem::Model& model = solver_->model();
  in.rigid_poses.assign(model.rigid.size(), std::nullopt);
  for (size_t b = 0; b < bones_.size(); ++b) {
    for (int a : bones_[b].attachments) in.rigid_poses[a] = m.at(b);
    for (int s : bones_[b].surfaces) contact_->SetPose(s, m.at(b));
  }
  return in;
}

void CoSimulation::Reset(const fem::State& state, const std::vector<Eigen::Isometry3d>& motions,
                         const std::vector<double>& activation) {
  state_ = state;
  motions_ = motions;
  activation_ = activation;
  ApplyMotions(motions_);
}

CoStepReport CoSimulation::Advance(double t1) {
  CoStepReport rep;
  rep.t0 = state_.time;
  rep.t1 = t1;
  if (!(t1 > state_.time)) {
    std::ostringstream os;
    os << "co-simulation: step end " << t1 << " s is not after the current time " << state_.time << " s";
    throw std::invalid_argument(os.str());
  }
  const double eps = 1e-12 * std::max(1.0, std::abs(t1));
  double h = t1 - state_.time;
  if (options_.carry_substep && h_next_ > 0) h = std::min(h, h_next_);
  while (state_.time < t1 - eps) {
    h = std::min(h, t1 - state_.time);
    // Land on t1 when the rest would be a sliver (sums of sub-steps carry round-off).
    const double t_end = state_.time + h >= t1 - std::max(eps, 1e-6 * h) ? t1 : state_.time + h;
    const double dt = t_end - state_.time;
    // 1. bone motions at the sub-step end.
    double t0 = Now();
    const std::vector<Eigen::Isometry3d> m =
        poses_ ? poses_->MotionsAt(t_end) : std::vector<Eigen::Isometry3d>(bones_.size(), Eigen::Isometry3d::Identity());
    fem::StepInputs in = ApplyMotions(m);
    rep.poses_seconds += Now() - t0;
    // 2. activation at the sub-step end (kept to go back on failure).
    t0 = Now();
    std::vector<double> snapshot, a = activation_;
    if (activation_src_) {
      snapshot = activation_src_->Snapshot();
      try {
        a = activation_src_->AdvanceTo(t_end);
      } catch (const std::exception& e) {
        activation_src_->Restore(snapshot);
        ApplyMotions(motions_);
        rep.reason = std::string("activation dynamics: ") + e.what();
        rep.activation_seconds += Now() - t0;
        return rep;
      }
    }
    in.region_activation = RegionActivation(a);
    rep.activation_seconds += Now() - t0;
    // 3. the FE step.
    t0 = Now();
    const fem::StepReport fe = solver_->Step(&state_, dt, in);
    rep.fe_seconds += Now() - t0;
    rep.assemble_seconds += fe.assemble_seconds;
    rep.factor_seconds += fe.factor_seconds;
    rep.solve_seconds += fe.solve_seconds;
    rep.iterations += fe.iterations;
    rep.factorizations += fe.factorizations;
    rep.last_fe = fe;
    if (options_.on_attempt) options_.on_attempt(fe);
    if (fe.converged) {
      ++rep.substeps;
      rep.stabilization_energy += fe.stabilization_energy;
      motions_ = m;
      activation_ = a;
      if (options_.carry_substep && (rep.failed_attempts > 0 || h_next_ > 0)) {
        // Grow after an easy sub-step (few iterations), keep the size otherwise.
        h = fe.iterations <= options_.easy_iterations ? 2 * dt : dt;
        h_next_ = h >= t1 - rep.t0 - eps ? 0.0 : h;  // back to whole steps once they fit
      }
      continue;
    }
    // 4. failed: back to the sub-step start, half the step.
    ++rep.failed_attempts;
    if (activation_src_) activation_src_->Restore(snapshot);
    ApplyMotions(motions_);
    h = 0.5 * dt;
    if (options_.carry_substep) h_next_ = h;
    if (h < options_.dt_min) {
      std::ostringstream os;
      os << "the FE step from t = " << state_.time << " s was cut below dt_min = " << options_.dt_min
         << " s; last failure: " << fe.reason;
      rep.reason = os.str();
      return rep;
    }
  }
  rep.converged = true;
  rep.activation = activation_;
  return rep;
}

}  // namespace cosim::coupling
