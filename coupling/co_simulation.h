// The co-simulation loop: a skeleton moves the bones, muscle activation
// dynamics turn excitation into activation, and the implicit FE solver finds
// the muscles' equilibrium, one time step after the other.
//
// One step, t_n -> t_{n+1} (CoSimulation::Advance), read top-down:
//   1. bone motions at t_{n+1}: PoseSource gives, per bone, the rigid motion
//      of its points in the FE frame relative to the reference pose q_ref
//      (fem::ModelFrameMotion: skeleton poses in metres -> FE millimetres);
//      every FE attachment set and rigid contact surface of that bone gets
//      the same motion (one pose channel per bone);
//   2. activation at t_{n+1}: ActivationSource integrates the activation
//      dynamics (CVODE) exactly to the step end, per muscle; each muscle's FE
//      regions get its activation;
//   3. one FE step (fem::Solver::Step, with contact);
//   4. on failure: the FE state is unchanged (Solver::Step), the contact
//      history is rolled back (ForceContributor::Rollback) and the
//      activation dynamics are restored to t_n (ActivationSource::Restore);
//      the step is cut in half and the sub-steps re-evaluate poses and
//      activation at their own times, down to dt_min.
// Outputs are the caller's (CoSimObserver; coupling/co_sim_outputs.h).
//
// The loop never sees files: the caller builds the FE solver (fem/io
// FeSession), the sources (a Skeleton and EMG, or values supplied by another
// program: SuppliedPoses, SuppliedActivation) and reads the state.
// Units: time [s], FE in mm, N, MPa; activation [-].
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "coupling/activation_dynamics.h"
#include "fem/contact.h"
#include "fem/solver.h"

namespace cosim::coupling {

// Bone motions in the FE frame at time t [mm].
class PoseSource {
 public:
  virtual ~PoseSource() = default;
  virtual int NumBones() const = 0;
  // Per bone: the motion from the reference pose (identity at q_ref).
  virtual std::vector<Eigen::Isometry3d> MotionsAt(double t) = 0;
};

// Activation per muscle, integrated step by step with retries.
class ActivationSource {
 public:
  virtual ~ActivationSource() = default;
  virtual int NumMuscles() const = 0;
  // Advances from the current time to t1 and returns the activations at t1.
  virtual std::vector<double> AdvanceTo(double t1) = 0;
  virtual double Time() const = 0;
  // A snapshot of the dynamics (time and state) and going back to it.
  virtual std::vector<double> Snapshot() const = 0;
  virtual void Restore(const std::vector<double>& snapshot) = 0;
  // Activations at Time().
  virtual std::vector<double> Current() const = 0;
};

// Poses from a function of time (e.g. a skeleton's IK), in the FE frame.
class FunctionPoses : public PoseSource {
 public:
  using Function = std::function<std::vector<Eigen::Isometry3d>(double t)>;
  FunctionPoses(int num_bones, Function f) : n_(num_bones), f_(std::move(f)) {}
  int NumBones() const override { return n_; }
  std::vector<Eigen::Isometry3d> MotionsAt(double t) override;

 private:
  int n_;
  Function f_;
};

// Poses supplied by the caller at the end of each step (the embedding API):
// inside a step (cut-back sub-steps) the motion is interpolated between the
// previously supplied pose and the new one (translation linearly, rotation by
// spherical linear interpolation). Identity at t0.
class SuppliedPoses : public PoseSource {
 public:
  explicit SuppliedPoses(int num_bones, double t0);
  int NumBones() const override { return static_cast<int>(end_.size()); }
  // The motions at time t1 (> the last time given); throws std::invalid_argument
  // for a wrong count, non-finite or improper (det != 1) rotations.
  void Set(double t1, const std::vector<Eigen::Isometry3d>& motions);
  std::vector<Eigen::Isometry3d> MotionsAt(double t) override;

 private:
  double t_start_, t_end_;
  std::vector<Eigen::Isometry3d> start_, end_;
};

// Activation dynamics from excitations u(t) (coupling/activation_dynamics.h),
// integrated by CVODE exactly to each step end (stop time). CVODE restarts
// from the state at every step start, so a retried or resumed step is
// bitwise the step taken directly.
class CvodeActivation : public ActivationSource {
 public:
  explicit CvodeActivation(ActivationIntegrator integrator) : integrator_(std::move(integrator)) {}
  int NumMuscles() const override { return integrator_.NumMuscles(); }
  std::vector<double> AdvanceTo(double t1) override;
  double Time() const override { return integrator_.Time(); }
  std::vector<double> Snapshot() const override;
  void Restore(const std::vector<double>& snapshot) override;
  std::vector<double> Current() const override { return integrator_.Activations(); }
  const ActivationIntegrator& integrator() const { return integrator_; }

 private:
  ActivationIntegrator integrator_;
};

// Activations supplied by the caller at the end of each step (embedding
// API), interpolated linearly inside a step; values must be in [0, 1].
class SuppliedActivation : public ActivationSource {
 public:
  SuppliedActivation(int num_muscles, double t0);
  int NumMuscles() const override { return static_cast<int>(end_.size()); }
  void Set(double t1, const std::vector<double>& activations);
  std::vector<double> AdvanceTo(double t1) override;
  double Time() const override { return t_; }
  std::vector<double> Snapshot() const override;
  void Restore(const std::vector<double>& snapshot) override;
  std::vector<double> Current() const override;

 private:
  double t_start_, t_end_, t_;
  std::vector<double> start_, end_;
};

// Which FE pieces a bone moves.
struct BoneChannel {
  std::string name;
  std::vector<int> attachments;  // indices into Model::rigid
  std::vector<int> surfaces;     // indices into the Contact's rigid surfaces
};

// Which FE regions a muscle's activation drives (its bellies; tendons stay passive).
struct MuscleChannel {
  std::string name;
  std::vector<int> regions;  // indices into Mesh::region_names
};

struct CoSimOptions {
  double dt_min = 1e-6;  // smallest sub-step after cut-backs [s]
  // After a cut-back the sub-step doubles after each converged one, and the
  // size reached carries over to the next Advance (so a hard phase does not
  // retry the whole step, and fail, at every step). false: every Advance
  // starts with the whole step.
  bool carry_substep = true;
  int easy_iterations = 4;  // a converged sub-step with at most this many iterations doubles the next
  // Called after every FE attempt (converged or not) with its report: for
  // diagnostics (residual histories); may be empty.
  std::function<void(const fem::StepReport&)> on_attempt;
};

struct CoStepReport {
  bool converged = false;
  double t0 = 0, t1 = 0;        // [s]
  int substeps = 0;             // converged FE sub-steps that made up the step
  int failed_attempts = 0;      // FE attempts that failed and were cut back
  int iterations = 0, factorizations = 0;
  double stabilization_energy = 0;  // dissipated by viscous stabilisation in the converged sub-steps [mJ]
  std::vector<double> activation;  // per muscle at the end [-]
  std::string reason;              // why the step failed ("" if converged)
  fem::StepReport last_fe;         // the last FE attempt
  // Wall time by phase [s].
  double poses_seconds = 0, activation_seconds = 0, assemble_seconds = 0, factor_seconds = 0,
         solve_seconds = 0, fe_seconds = 0;
};

class CoSimulation {
 public:
  // solver and contact (nullptr if none) are the caller's (fem/io FeSession);
  // the sources are not owned; all must outlive the loop. Throws
  // std::invalid_argument naming the channel for an index out of range or a
  // source of the wrong size.
  CoSimulation(fem::Solver* solver, fem::Contact* contact, std::vector<BoneChannel> bones,
               std::vector<MuscleChannel> muscles, PoseSource* poses, ActivationSource* activation,
               fem::State initial, CoSimOptions options = {});

  // One step from state().time to t1 (> state().time); see the header.
  CoStepReport Advance(double t1);

  const fem::State& state() const { return state_; }
  fem::State& mutable_state() { return state_; }  // checkpoint restore
  // At state().time: each bone's motion and each muscle's activation.
  const std::vector<Eigen::Isometry3d>& motions() const { return motions_; }
  const std::vector<double>& activation() const { return activation_; }
  const std::vector<BoneChannel>& bones() const { return bones_; }
  const std::vector<MuscleChannel>& muscles() const { return muscles_; }
  // The region activations the FE step gets for muscle activations `a`.
  std::vector<double> RegionActivation(const std::vector<double>& a) const;
  // The FE inputs (and contact poses, applied) for bone motions `m`.
  fem::StepInputs ApplyMotions(const std::vector<Eigen::Isometry3d>& m);
  // Restarting from a checkpoint: the state, motions and activations there.
  void Reset(const fem::State& state, const std::vector<Eigen::Isometry3d>& motions,
             const std::vector<double>& activation);
  // The sub-step the next Advance tries first (0: the whole step), carried
  // over after cut-backs; part of a checkpoint.
  double next_substep() const { return h_next_; }
  void set_next_substep(double h) { h_next_ = h; }

 private:
  fem::Solver* solver_;
  fem::Contact* contact_;
  std::vector<BoneChannel> bones_;
  std::vector<MuscleChannel> muscles_;
  PoseSource* poses_;
  ActivationSource* activation_src_;
  CoSimOptions options_;
  fem::State state_;
  std::vector<Eigen::Isometry3d> motions_;
  std::vector<double> activation_;
  double h_next_ = 0;  // sub-step to try next (after cut-backs), 0 = the whole step
};

}  // namespace cosim::coupling
