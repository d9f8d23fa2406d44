#include "multibody/ik.h"

#include <tinyxml2.h>

#include <cmath>
#include <sstream>

#include "multibody/marker_filter.h"
#include "multibody/system_internal.h"

namespace cosim::multibody {

// Two assemblers on the same markers: `free` ignores coordinate ranges (L-BFGS, converges to
// the requested accuracy); `bounded` restricts clamped coordinates to their ranges (Simbody
// then uses a bound-constrained optimizer that stops earlier). A frame is predicted by
// GaussNewtonPredict (same objective as `free`), solved with `free` from there, and
// re-solved with `bounded` only if a clamped coordinate left its range.
struct InverseKinematics::Impl {
  const SkeletonSystem& sys;
  // Gauss-Newton predictor (see GaussNewtonPredict): stations whose ground positions enter
  // the objective, in order: the used markers (observation order), then both points of
  // every point constraint.
  bool predictor = true;
  double accuracy = 1e-5;
  double constraint_weight = 1e4;  // finite penalty weight of the predictor objective
  SimTK::Array_<SimTK::MobilizedBodyIndex> st_body;
  SimTK::Array_<SimTK::Vec3> st_point;
  std::vector<double> obs_weight;      // per observation
  std::vector<SimTK::QIndex> free_q;   // unlocked q's of the state
  int n_constraints = 0;
  SimTK::Matrix_<SimTK::SpatialVec> jsys;  // system Jacobian (bodies x nu)
  SimTK::Vector unit_q, ninv_col;
  Eigen::MatrixXd ninv;                // NInv restricted to the free q's (nu x n_free)
  Eigen::MatrixXd js_e;                // station Jacobian d p / d u (3 n_st x nu) [m]
  Eigen::MatrixXd jq;                  // d p / d q_free (3 n_st x n_free)
  Eigen::VectorXd res;                 // station residuals (markers: model - observed; constraints: p1 - p2)
  Eigen::MatrixXd hess;
  Eigen::MatrixXd damped, jc;
  Eigen::VectorXd grad, step, q_try;
  int predictor_iterations = 0;        // of the last frame (diagnostics)
  SimTK::Assembler free_asm, bounded_asm;
  SimTK::Markers* free_markers = nullptr;     // owned by free_asm
  SimTK::Markers* bounded_markers = nullptr;  // owned by bounded_asm
  bool has_bounds = false;
  std::vector<int> obs_trial_index;    // observation ix -> trial marker index
  std::vector<int> obs_model_index;    // observation ix -> model marker index
  SimTK::Array_<SimTK::Vec3> obs;
  SimTK::State state;
  bool first = true;
  explicit Impl(const SkeletonSystem& s)
      : sys(s), free_asm(*s.internals().system), bounded_asm(*s.internals().system) {}
  // Objective of the Assembler's Markers goal (weight 1) plus the point-constraint penalty
  // (constraint_weight * |p1 - p2|^2 / 2) at the state's q's; fills `res`. Realizes
  // Position. [m^2]
  double Objective(SimTK::State& st) {
    sys.internals().system->realize(st, SimTK::Stage::Position);
    const SimTK::SimbodyMatterSubsystem& matter = *sys.internals().matter;
    const int n_obs = static_cast<int>(obs_weight.size());
    double wsum = 0, fm = 0, fc = 0;
    res.resize(3 * (n_obs + n_constraints));
    auto position = [&](int k) {
      const SimTK::Vec3 p = matter.getMobilizedBody(st_body[k]).findStationLocationInGround(st, st_point[k]);
      return Eigen::Vector3d(p[0], p[1], p[2]);
    };
    for (int o = 0; o < n_obs; ++o) {
      if (!obs[o].isFinite()) {
        res.segment<3>(3 * o).setZero();
        continue;
      }
      res.segment<3>(3 * o) = position(o) - Eigen::Vector3d(obs[o][0], obs[o][1], obs[o][2]);
      fm += obs_weight[o] * res.segment<3>(3 * o).squaredNorm();
      wsum += obs_weight[o];
    }
    for (int c = 0; c < n_constraints; ++c) {
      const int k1 = n_obs + 2 * c;
      res.segment<3>(3 * (n_obs + c)) = position(k1) - position(k1 + 1);
      fc += res.segment<3>(3 * (n_obs + c)).squaredNorm();
    }
    return 0.5 * fm / wsum + 0.5 * constraint_weight * fc;
  }
  // Levenberg-Marquardt (Gauss-Newton with adaptive diagonal damping and a 0.5 rad|m step
  // cap) on exactly the objective the free Assembler minimizes, from the state's q's. Stops
  // when the Assembler's own L-BFGS convergence test (|g_i| max(1,|q_i|) / max(0.1, f) <=
  // accuracy, g = df/dq) holds with a factor 2 to spare, so that the Assembler then accepts
  // the point after one evaluation; not tighter, so that nearly flat directions (e.g. near
  // gimbal lock) are not chased far. Leaves the best point found in `st`. Returns whether
  // it converged.
  bool GaussNewtonPredict(SimTK::State& st) {
    const SimTK::SimbodyMatterSubsystem& matter = *sys.internals().matter;
    const int n_obs = static_cast<int>(obs_weight.size());
    const int nf = static_cast<int>(free_q.size());
    const int nu = st.getNU();
    double f = Objective(st);
    double lambda = 1e-6;
    predictor_iterations = 0;
    bool fresh = true;  // Jacobian must be recomputed at the current point
    for (int eval = 0; eval < 30; ++eval) {
      if (fresh) {
        // Jacobian of the station positions w.r.t. the free q's: JS * NInv, with the station
        // Jacobian JS from the system Jacobian (one pass per mobility instead of three per
        // station in calcStationJacobian): dp/du = dv_B/du + dw_B/du x (p - o_B).
        matter.calcSystemJacobian(st, jsys);
        js_e.resize(3 * static_cast<Eigen::Index>(st_body.size()), nu);
        for (int k = 0; k < static_cast<int>(st_body.size()); ++k) {
          const SimTK::MobilizedBody& mb = matter.getMobilizedBody(st_body[k]);
          const SimTK::Vec3 r = mb.getBodyRotation(st) * st_point[k];  // [m], in ground
          for (int u = 0; u < nu; ++u) {
            const SimTK::SpatialVec& V = jsys(st_body[k], u);
            const SimTK::Vec3 v = V[1] + V[0] % r;
            for (int d = 0; d < 3; ++d) js_e(3 * k + d, u) = v[d];
          }
        }
        unit_q.resize(st.getNQ());
        unit_q = 0;
        ninv.resize(nu, nf);
        for (int j = 0; j < nf; ++j) {
          unit_q[free_q[j]] = 1;
          matter.multiplyByNInv(st, false, unit_q, ninv_col);
          unit_q[free_q[j]] = 0;
          for (int u = 0; u < nu; ++u) ninv(u, j) = ninv_col[u];
        }
        jq.noalias() = js_e * ninv;
        double wsum = 0;
        for (int o = 0; o < n_obs; ++o)
          if (obs[o].isFinite()) wsum += obs_weight[o];
        hess.setZero(nf, nf);
        grad.setZero(nf);
        for (int o = 0; o < n_obs; ++o) {
          if (!obs[o].isFinite()) continue;
          const auto J = jq.middleRows<3>(3 * o);
          const double w = obs_weight[o] / wsum;
          hess.noalias() += w * J.transpose() * J;
          grad.noalias() += w * J.transpose() * res.segment<3>(3 * o);
        }
        for (int c = 0; c < n_constraints; ++c) {
          const int k1 = n_obs + 2 * c;
          jc = jq.middleRows<3>(3 * k1) - jq.middleRows<3>(3 * k1 + 3);
          hess.noalias() += constraint_weight * jc.transpose() * jc;
          grad.noalias() += constraint_weight * jc.transpose() * res.segment<3>(3 * (n_obs + c));
        }
        // Convergence test of Simbody's L-BFGS.
        const double fscale = 1.0 / std::max(0.1, std::abs(f));
        bool converged = true;
        for (int j = 0; j < nf && converged; ++j)
          if (std::abs(grad[j]) * fscale * std::max(1.0, std::abs(st.getQ()[free_q[j]])) > 0.5 * accuracy)
            converged = false;
        if (converged) return true;
        q_try.resize(nf);
        for (int j = 0; j < nf; ++j) q_try[j] = st.getQ()[free_q[j]];
        fresh = false;
      }
      damped = hess;
      const double floor = 1e-12 * std::max(hess.diagonal().maxCoeff(), 1e-300);
      for (int j = 0; j < nf; ++j) damped(j, j) += lambda * std::max(hess(j, j), floor) + floor;
      step = damped.ldlt().solve(-grad);
      if (!step.allFinite()) break;
      const double largest = step.cwiseAbs().maxCoeff();
      if (largest > 0.5) step *= 0.5 / largest;  // [rad | m]
      for (int j = 0; j < nf; ++j) st.updQ()[free_q[j]] = q_try[j] + step[j];
      const double f_new = Objective(st);
      if (f_new < f) {
        f = f_new;
        lambda = std::max(lambda * 0.1, 1e-9);
        fresh = true;
        ++predictor_iterations;
      } else {
        lambda *= 10;
        if (lambda > 1e6) break;
      }
    }
    // Not converged: leave the best point found (the last accepted one; st may hold a
    // rejected trial point).
    if (!fresh) {
      for (int j = 0; j < nf; ++j) st.updQ()[free_q[j]] = q_try[j];
      Objective(st);
    }
    return false;
  }
  void ClampToRanges(SimTK::State& st) const {
    const SystemInternals& in = sys.internals();
    for (int i = 0; i < sys.NumCoordinates(); ++i) {
      const Coordinate& c = sys.coordinate(i);
      if (!c.clamped || c.locked) continue;
      const auto& mb = in.matter->getMobilizedBody(in.coords[i].mobod);
      const double v = mb.getOneQ(st, in.coords[i].q);
      mb.setOneQ(st, in.coords[i].q, std::min(std::max(v, c.range_min), c.range_max));
    }
    in.system->realize(st, SimTK::Stage::Position);
  }
  bool InRange(const SimTK::State& st) const {
    const SystemInternals& in = sys.internals();
    for (int i = 0; i < sys.NumCoordinates(); ++i) {
      const Coordinate& c = sys.coordinate(i);
      if (!c.clamped || c.locked) continue;
      const double v = in.matter->getMobilizedBody(in.coords[i].mobod).getOneQ(st, in.coords[i].q);
      if (v < c.range_min - 1e-9 || v > c.range_max + 1e-9) return false;
    }
    return true;
  }
};

InverseKinematics::InverseKinematics(const SkeletonSystem& system,
                                     const std::vector<std::string>& observed_names,
                                     const IkOptions& options)
    : impl_(std::make_unique<Impl>(system)) {
  Impl& im = *impl_;
  const SystemInternals& in = system.internals();
  const Model& model = system.model();
  im.free_markers = new SimTK::Markers();
  im.bounded_markers = new SimTK::Markers();
  SimTK::Array_<SimTK::String> order;
  for (int t = 0; t < static_cast<int>(observed_names.size()); ++t) {
    const int k = model.MarkerIndex(observed_names[t]);
    if (k < 0) continue;
    double w = options.default_weight;
    if (auto it = options.marker_weights.find(observed_names[t]); it != options.marker_weights.end())
      w = it->second;
    if (!(w > 0)) continue;
    const Marker& mk = model.markers[k];
    const int b = model.BodyIndex(mk.body);
    const SimTK::MobilizedBodyIndex mb = b < 0 ? SimTK::GroundIndex : in.body_mobod[b];
    im.free_markers->addMarker(mk.name, mb, ToVec3(mk.location), w);
    im.bounded_markers->addMarker(mk.name, mb, ToVec3(mk.location), w);
    order.push_back(mk.name);
    im.obs_trial_index.push_back(t);
    im.obs_model_index.push_back(k);
    im.obs_weight.push_back(w);
    im.st_body.push_back(mb);
    im.st_point.push_back(ToVec3(mk.location));
    used_names_.push_back(mk.name);
  }
  for (const PointConstraint& pc : model.point_constraints) {
    const int b1 = model.BodyIndex(pc.body_1), b2 = model.BodyIndex(pc.body_2);
    im.st_body.push_back(b1 < 0 ? SimTK::GroundIndex : in.body_mobod[b1]);
    im.st_point.push_back(ToVec3(pc.location_1));
    im.st_body.push_back(b2 < 0 ? SimTK::GroundIndex : in.body_mobod[b2]);
    im.st_point.push_back(ToVec3(pc.location_2));
    ++im.n_constraints;
  }
  if (im.obs_trial_index.size() < 3) {
    delete im.free_markers;
    delete im.bounded_markers;
    throw ModelError("inverse kinematics: only " + std::to_string(im.obs_trial_index.size()) +
                     " trial markers match weighted markers of model '" + model.name +
                     "' (need >= 3); check marker names and weights");
  }
  im.free_markers->defineObservationOrder(order);
  im.bounded_markers->defineObservationOrder(order);
  im.free_asm.adoptAssemblyGoal(im.free_markers);
  im.bounded_asm.adoptAssemblyGoal(im.bounded_markers);
  im.free_asm.setAccuracy(options.accuracy);
  im.bounded_asm.setAccuracy(options.accuracy);
  if (std::isfinite(options.constraint_weight)) {
    im.free_asm.setSystemConstraintsWeight(options.constraint_weight);
    im.bounded_asm.setSystemConstraintsWeight(options.constraint_weight);
  }
  im.state = in.default_state;
  Eigen::VectorXd q0 = options.initial_coordinates.size() == system.NumCoordinates()
                           ? options.initial_coordinates
                           : system.DefaultCoordinates();
  for (int i = 0; i < system.NumCoordinates(); ++i) {
    const Coordinate& c = system.coordinate(i);
    const auto& ref = in.coords[i];
    if (c.locked) {
      q0[i] = c.default_value;
      im.free_asm.lockQ(ref.mobod, SimTK::MobilizerQIndex(ref.q));
      im.bounded_asm.lockQ(ref.mobod, SimTK::MobilizerQIndex(ref.q));
    } else if (c.clamped && options.restrict_clamped_to_range) {
      im.has_bounds = true;
      im.bounded_asm.restrictQ(ref.mobod, SimTK::MobilizerQIndex(ref.q), c.range_min, c.range_max);
      q0[i] = std::min(std::max(q0[i], c.range_min), c.range_max);
    }
  }
  in.SetCoordinates(im.state, q0);
  // The predictor works on the coordinates' q's; every q in use must be a coordinate (true
  // for all joints SkeletonSystem builds; the state may hold unused q slots, e.g. the 4th of
  // an Euler-angle Ellipsoid mobilizer) and the constraints must be a finite penalty.
  int q_in_use = 0;
  for (int b = 0; b < in.matter->getNumBodies(); ++b)
    q_in_use += in.matter->getMobilizedBody(SimTK::MobilizedBodyIndex(b)).getNumQ(im.state);
  im.accuracy = options.accuracy;
  im.constraint_weight = options.constraint_weight;
  im.predictor = options.gauss_newton_predictor && std::isfinite(options.constraint_weight) &&
                 q_in_use == system.NumCoordinates();
  for (int i = 0; i < system.NumCoordinates(); ++i) {
    if (system.coordinate(i).locked) continue;
    const auto& ref = in.coords[i];
    im.free_q.push_back(SimTK::QIndex(in.matter->getMobilizedBody(ref.mobod).getFirstQIndex(im.state) + ref.q));
  }
  im.obs.assign(im.obs_trial_index.size(), SimTK::Vec3(SimTK::NaN));
}

InverseKinematics::~InverseKinematics() = default;

Eigen::VectorXd InverseKinematics::SolveFrame(double time, const std::vector<Eigen::Vector3d>& observed) {
  Impl& im = *impl_;
  const SystemInternals& in = im.sys.internals();
  int n_obs = 0;
  for (size_t o = 0; o < im.obs_trial_index.size(); ++o) {
    const int t = im.obs_trial_index[o];
    if (t >= static_cast<int>(observed.size()))
      throw std::invalid_argument("InverseKinematics::SolveFrame: " + std::to_string(observed.size()) +
                                  " positions given, trial has more markers");
    const Eigen::Vector3d& p = observed[t];
    if (p.allFinite()) {
      im.obs[o] = SimTK::Vec3(p.x(), p.y(), p.z());
      ++n_obs;
    } else {
      im.obs[o] = SimTK::Vec3(SimTK::NaN);
    }
  }
  if (n_obs == 0)
    throw std::runtime_error("inverse kinematics: no marker observed at t = " + std::to_string(time) + " s");
  im.free_markers->moveAllObservations(im.obs);
  last_warning_.clear();
  im.state.updTime() = time;
  auto run = [&](SimTK::Assembler& a, bool fresh) {
    try {
      if (fresh) {
        a.initialize(im.state);
        a.assemble();
      } else {
        a.track(time);
      }
    } catch (const std::exception& e) {
      // The assembler keeps its best iterate; accept it and report.
      last_warning_ = "t = " + std::to_string(time) + " s: assembler did not reach the accuracy (" +
                      std::string(e.what()).substr(0, 200) + ")";
    }
    a.updateFromInternalState(im.state);
    last_gradient_evals_ += a.getNumGoalGradientEvals();
  };
  last_gradient_evals_ = 0;
  im.free_asm.resetStats();
  im.bounded_asm.resetStats();
  if (im.predictor) {
    // Gauss-Newton from the previous frame's solution, then the Assembler from there: it
    // accepts the point when its own convergence test passes, else continues with L-BFGS.
    im.GaussNewtonPredict(im.state);
    if (im.first) {
      run(im.free_asm, true);
    } else {
      // Start the (initialized) Assembler at the predicted q's. Simbody 3.7 has no public
      // setter for the internal q's alone, and setInternalState() copies the whole State
      // and re-initializes the optimizer (16 % of the frame time); the internal State is a
      // non-const member, and track() starts from its q's.
      const_cast<SimTK::State&>(im.free_asm.getInternalState()).updQ() = im.state.getQ();
      run(im.free_asm, false);
    }
  } else {
    run(im.free_asm, im.first);
  }
  im.first = false;
  if (im.has_bounds && !im.InRange(im.state)) {
    // Re-solve with the clamped ranges enforced, from the free solution projected onto the
    // ranges (feasible and usually close to the bounded optimum); the free assembler
    // continues from that result next frame.
    im.bounded_markers->moveAllObservations(im.obs);
    im.ClampToRanges(im.state);
    run(im.bounded_asm, true);
    im.free_asm.initialize(im.state);
  }
  in.system->realize(im.state, SimTK::Stage::Position);
  // Errors over observed markers (unweighted), from the model itself.
  double sum = 0, mx = 0;
  last_max_marker_.clear();
  const Model& model = im.sys.model();
  for (size_t o = 0; o < im.obs_trial_index.size(); ++o) {
    if (!im.obs[o].isFinite()) continue;
    const Marker& mk = model.markers[im.obs_model_index[o]];
    const Eigen::Vector3d p = in.MarkerPosition(im.state, mk, model);
    const double e = (p - observed[im.obs_trial_index[o]]).norm();
    sum += e * e;
    if (e >= mx) {
      mx = e;
      last_max_marker_ = mk.name;
    }
  }
  last_constraint_ = 0.0;
  for (const PointConstraint& pc : model.point_constraints) {
    Marker a{"", pc.body_1, pc.location_1, false}, b{"", pc.body_2, pc.location_2, false};
    last_constraint_ = std::max(last_constraint_, (in.MarkerPosition(im.state, a, model) -
                                                   in.MarkerPosition(im.state, b, model)).norm());
  }
  last_rms_ = std::sqrt(sum / n_obs);
  last_max_ = mx;
  last_observed_ = n_obs;
  return in.GetCoordinates(im.state);
}

IkResult SolveIk(const SkeletonSystem& system, const mocap::MarkerTrajectories& input,
                 const IkOptions& options) {
  if (!(options.marker_lowpass_hz >= 0))
    throw ModelError("inverse kinematics: marker low-pass cut-off must be >= 0 Hz (0 = off), got " +
                     std::to_string(options.marker_lowpass_hz));
  mocap::MarkerTrajectories filtered;
  if (options.marker_lowpass_hz > 0) filtered = LowPassMarkers(input, options.marker_lowpass_hz);
  const mocap::MarkerTrajectories& trial = options.marker_lowpass_hz > 0 ? filtered : input;
  InverseKinematics ik(system, trial.names, options);
  IkResult r;
  r.coordinate_names = system.coordinate_names();
  for (int i = 0; i < system.NumCoordinates(); ++i) r.rotational.push_back(system.coordinate(i).rotational);
  r.markers = ik.used_markers();
  std::vector<int> frames;
  for (int f = 0; f < trial.NumFrames(); ++f)
    if (trial.time_s[f] >= options.start_time - 1e-9 && trial.time_s[f] <= options.end_time + 1e-9)
      frames.push_back(f);
  if (frames.empty())
    throw ModelError("inverse kinematics: no trial frame in the time range [" +
                     std::to_string(options.start_time) + ", " + std::to_string(options.end_time) + "] s");
  r.q.resize(static_cast<int>(frames.size()), system.NumCoordinates());
  Eigen::VectorXd last = system.DefaultCoordinates();
  for (size_t i = 0; i < frames.size(); ++i) {
    const int f = frames[i];
    r.time.push_back(trial.time_s[f]);
    try {
      last = ik.SolveFrame(trial.time_s[f], trial.positions[f]);
      r.rms_error.push_back(ik.last_rms_error());
      r.max_error.push_back(ik.last_max_error());
      r.max_error_marker.push_back(ik.last_max_marker());
      r.markers_observed.push_back(ik.last_observed());
      r.constraint_error.push_back(ik.last_constraint_error());
      if (!ik.last_warning().empty()) r.warnings.push_back(ik.last_warning());
    } catch (const std::runtime_error& e) {  // no markers this frame: hold the last pose
      r.rms_error.push_back(0.0);
      r.max_error.push_back(0.0);
      r.max_error_marker.push_back("");
      r.markers_observed.push_back(0);
      r.constraint_error.push_back(0.0);
      r.warnings.push_back(e.what());
    }
    r.q.row(static_cast<int>(i)) = last.transpose();
  }
  return r;
}

mocap::Table IkResult::CoordinatesTable() const {
  mocap::Table t;
  t.name = "Coordinates";
  t.labels = coordinate_names;
  t.time = time;
  t.in_degrees = true;
  t.data = q;
  for (int c = 0; c < static_cast<int>(rotational.size()); ++c)
    if (rotational[c]) t.data.col(c) *= 180.0 / M_PI;
  t.comments = {"Units are S.I. units (second, meters, Newtons, ...)",
                "If the header above contains a line with 'inDegrees', this indicates whether rotational values are in degrees (yes) or radians (no).",
                "Written by cosim (Simbody Assembler inverse kinematics)."};
  return t;
}

mocap::Table IkResult::ErrorsTable() const {
  mocap::Table t;
  t.name = "MarkerErrors";
  t.labels = {"rms_error_m", "max_error_m", "markers_observed", "constraint_error_m"};
  t.time = time;
  t.data.resize(static_cast<int>(time.size()), 4);
  for (size_t i = 0; i < time.size(); ++i) {
    t.data(i, 0) = rms_error[i];
    t.data(i, 1) = max_error[i];
    t.data(i, 2) = markers_observed[i];
    t.data(i, 3) = constraint_error[i];
  }
  return t;
}

IkOptions ReadIkSetup(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS)
    throw ModelError(path + ": cannot read IK setup XML (" + std::string(doc.ErrorStr()) + ")");
  const tinyxml2::XMLElement* tool = doc.FirstChildElement("OpenSimDocument");
  tool = tool ? tool->FirstChildElement("InverseKinematicsTool") : doc.FirstChildElement("InverseKinematicsTool");
  if (!tool) throw ModelError(path + ": no <InverseKinematicsTool>");
  IkOptions o;
  auto number = [&](const tinyxml2::XMLElement* e) {
    const char* t = e->GetText();
    char* end = nullptr;
    const double v = t ? std::strtod(t, &end) : NAN;
    if (!t || end == t || !std::isfinite(v))
      throw ModelError(path + ":" + std::to_string(e->GetLineNum()) + ": <" + e->Name() +
                       ">: not a finite number: '" + (t ? t : "") + "'");
    return v;
  };
  if (const auto* a = tool->FirstChildElement("accuracy")) o.accuracy = number(a);
  if (const auto* cw = tool->FirstChildElement("constraint_weight"); cw && cw->GetText()) {
    const std::string v = cw->GetText();
    // "Infinity" (OpenSim's default) keeps cosim's default penalty weight (see IkOptions).
    if (v.find("nf") == std::string::npos) o.constraint_weight = number(cw);
  }
  if (const auto* tr = tool->FirstChildElement("time_range"); tr && tr->GetText()) {
    std::istringstream is(tr->GetText());
    if (!(is >> o.start_time >> o.end_time) || o.start_time > o.end_time)
      throw ModelError(path + ":" + std::to_string(tr->GetLineNum()) + ": <time_range>: expected 't0 t1', got '" +
                       tr->GetText() + "'");
  }
  const auto* set = tool->FirstChildElement("IKTaskSet");
  const auto* objs = set ? set->FirstChildElement("objects") : nullptr;
  for (const auto* t = objs ? objs->FirstChildElement() : nullptr; t; t = t->NextSiblingElement()) {
    if (std::string(t->Name()) != "IKMarkerTask") continue;  // coordinate tasks: not supported
    const char* n = t->Attribute("name");
    if (!n) throw ModelError(path + ":" + std::to_string(t->GetLineNum()) + ": IKMarkerTask without name");
    double w = 1.0;
    if (const auto* we = t->FirstChildElement("weight")) w = number(we);
    if (w < 0) throw ModelError(path + ":" + std::to_string(t->GetLineNum()) + ": negative weight for '" + n + "'");
    const auto* ap = t->FirstChildElement("apply");
    if (ap && ap->GetText() && std::string(ap->GetText()).find("false") != std::string::npos) w = 0.0;
    o.marker_weights[n] = w;
  }
  return o;
}

}  // namespace cosim::multibody
