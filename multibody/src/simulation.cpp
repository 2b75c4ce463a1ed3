#include "occusim/multibody/simulation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace occusim::multibody {

namespace {
// The element array of a (non-view, hence contiguous) Vector; empty vectors give nullptr.
double* contiguous(SimTK::Vector& v) {
  if (v.size() == 0) return nullptr;
  if (!v.hasContiguousData()) throw std::logic_error("Simulation: a state vector is not contiguous");
  return v.updContiguousScalarData();
}
}  // namespace

// Articulated-body forward dynamics of the tree (Jain's form, the recursion Simbody's realize
// (Acceleration) uses: Jain 2011, "Robot and Multibody Dynamics", ch. 7; Featherstone's ABA), in
// plain doubles. Inputs from the state realized to Dynamics: body poses, hinge matrices H
// (getHCol), the cross-mobilizer Coriolis accelerations a (getMobilizerCoriolisAcceleration), the
// applied body and mobility forces; the gyroscopic forces b from our own velocity recursion. All
// spatial quantities in Ground, about each body's origin, [angular; linear]; Phi shifts from a
// body's origin to its parent's (r = p - p_parent). Inward: P = M + sum_c Phi P+_c Phi^T,
// z = P a + b - F + sum_c Phi z+_c, D = H^T P H, G = P H D^-1, eps = T - H^T z, z+ = z + G eps,
// P+ = P - G H^T P. Outward: A+ = Phi^T A_parent, udot = D^-1 eps - G^T A+, A = A+ + H udot + a.
// (Simbody's own solve, realize(Acceleration), costs about twice as much with Debian's
// assertion-enabled build: every small-matrix element access there is a checked call.)
struct Simulation::Aba {
  struct Body {
    const SimTK::MobilizedBody* mb = nullptr;
    int parent = 0, nu = 0, u0 = 0;
    double m = 0, c_B[3] = {}, I_B[9] = {};  // mass, centre of mass and inertia about Bo, in B
  };
  struct Work {
    double p[3], r[3];         // body origin in G; r = p - p_parent
    double H[6][6];            // H[j]: column j (j < nu)
    double a[6], z[6], A[6], V[6];  // V: spatial velocity (for the gyroscopic force)
    double P[6][6];
    double G[6][6];            // G[j]: column j
    double nu[6];              // D^-1 eps
  };
  std::vector<Body> bodies;  // index: MobilizedBodyIndex ([0] Ground, unused)
  std::vector<Work> work;

  // The tree's bodies, or false where the recursion does not apply (constraints, prescribed motion).
  bool build(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s) {
    if (matter.getNumConstraints() > 0) return false;
    const int n = matter.getNumBodies();
    bodies.assign(static_cast<std::size_t>(n), Body());
    work.assign(static_cast<std::size_t>(n), Work());
    for (SimTK::MobilizedBodyIndex k(1); k < n; ++k) {
      const SimTK::MobilizedBody& mb = matter.getMobilizedBody(k);
      if (mb.hasMotion() || mb.isLocked(s) || mb.getNumU(s) > 6) return false;
      Body& b = bodies[k];
      b.mb = &mb;
      b.parent = mb.getParentMobilizedBody().getMobilizedBodyIndex();
      if (b.parent >= k) return false;  // parents first (Simbody's order)
      b.nu = mb.getNumU(s);
      b.u0 = mb.getFirstUIndex(s);
      const SimTK::MassProperties& mp = mb.getBodyMassProperties(s);
      b.m = mp.getMass();
      const SimTK::Mat33 I = mp.getInertia().toMat33();  // about Bo, in B
      for (int i = 0; i < 3; ++i) {
        b.c_B[i] = mp.getMassCenter()[i];
        for (int j = 0; j < 3; ++j) b.I_B[3 * i + j] = I(i, j);
      }
      if (!(b.m > 0) || !std::isfinite(b.m)) return false;
    }
    return true;
  }

  // udot from a state realized to Dynamics.
  void solve(const SimTK::MultibodySystem& sys, const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
             double* udot) {
    const int n = static_cast<int>(bodies.size());
    const SimTK::SpatialVec* F = &sys.getRigidBodyForces(s, SimTK::Stage::Dynamics)[0];
    const SimTK::Vector& Tv = sys.getMobilityForces(s, SimTK::Stage::Dynamics);
    const double* T = Tv.size() ? &Tv[0] : nullptr;
    const SimTK::Vector& Uv = s.getU();
    const double* u = Uv.size() ? &Uv[0] : nullptr;
    // Per body (parents first): pose, H, a, V = Phi^T V_parent + H u, P = M (rigid spatial inertia
    // in G about Bo), z = b - F with the gyroscopic force b = [w x J w; m w x (w x c)].
    for (int k = 1; k < n; ++k) {
      const Body& b = bodies[static_cast<std::size_t>(k)];
      Work& w = work[static_cast<std::size_t>(k)];
      const SimTK::MobilizedBodyIndex mbx(k);
      const SimTK::Transform& X = b.mb->getBodyTransform(s);
      const SimTK::Mat33& R = X.R().asMat33();
      double Rm[9];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) Rm[3 * i + j] = R(i, j);
      for (int i = 0; i < 3; ++i) w.p[i] = X.p()[i];
      const Work& wp = work[static_cast<std::size_t>(b.parent)];
      for (int i = 0; i < 3; ++i) w.r[i] = b.parent ? w.p[i] - wp.p[i] : w.p[i];
      for (int j = 0; j < b.nu; ++j) {
        const SimTK::SpatialVec h = b.mb->getHCol(s, SimTK::MobilizerUIndex(j));
        for (int i = 0; i < 3; ++i) w.H[j][i] = h[0][i], w.H[j][3 + i] = h[1][i];
      }
      const SimTK::SpatialVec& a = matter.getMobilizerCoriolisAcceleration(s, mbx);
      for (int i = 0; i < 3; ++i) w.a[i] = a[0][i], w.a[3 + i] = a[1][i];
      if (b.parent) shift_acc(wp.V, w.r, w.V);  // (the same rigid shift as for accelerations)
      else
        for (double& x : w.V) x = 0;
      for (int j = 0; j < b.nu; ++j)
        for (int i = 0; i < 6; ++i) w.V[i] += w.H[j][i] * u[b.u0 + j];
      // c = R c_B; J = R I_B R^T; P = [[J, m[c]], [-m[c], m 1]].
      double c[3], RI[9];
      for (int i = 0; i < 3; ++i) c[i] = Rm[3 * i] * b.c_B[0] + Rm[3 * i + 1] * b.c_B[1] + Rm[3 * i + 2] * b.c_B[2];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) RI[3 * i + j] = Rm[3 * i] * b.I_B[j] + Rm[3 * i + 1] * b.I_B[3 + j] + Rm[3 * i + 2] * b.I_B[6 + j];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) w.P[i][j] = RI[3 * i] * Rm[3 * j] + RI[3 * i + 1] * Rm[3 * j + 1] + RI[3 * i + 2] * Rm[3 * j + 2];
      const double mc[3] = {b.m * c[0], b.m * c[1], b.m * c[2]};
      const double X3[3][3] = {{0, -mc[2], mc[1]}, {mc[2], 0, -mc[0]}, {-mc[1], mc[0], 0}};  // m [c]x
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          w.P[i][3 + j] = X3[i][j];
          w.P[3 + i][j] = -X3[i][j];
          w.P[3 + i][3 + j] = i == j ? b.m : 0.0;
        }
      const double* om = w.V;
      double Jw[3], wc[3];
      for (int i = 0; i < 3; ++i) Jw[i] = w.P[i][0] * om[0] + w.P[i][1] * om[1] + w.P[i][2] * om[2];
      cross3(om, c, wc);
      double g_ang[3], g_lin[3];
      cross3(om, Jw, g_ang);
      cross3(om, wc, g_lin);
      for (int i = 0; i < 3; ++i) {
        w.z[i] = g_ang[i] - F[k][0][i];
        w.z[3 + i] = b.m * g_lin[i] - F[k][1][i];
      }
    }
    // Inward pass (children have larger indices), outward pass.
    for (int k = n - 1; k >= 1; --k) {
      const Body& b = bodies[static_cast<std::size_t>(k)];
      Work* wp = b.parent ? &work[static_cast<std::size_t>(b.parent)] : nullptr;
      switch (b.nu) {
        case 0: weld_inward(work[static_cast<std::size_t>(k)], wp); break;
        case 1: inward<1>(work[static_cast<std::size_t>(k)], wp, T + b.u0); break;
        case 2: inward<2>(work[static_cast<std::size_t>(k)], wp, T + b.u0); break;
        case 3: inward<3>(work[static_cast<std::size_t>(k)], wp, T + b.u0); break;
        case 4: inward<4>(work[static_cast<std::size_t>(k)], wp, T + b.u0); break;
        case 5: inward<5>(work[static_cast<std::size_t>(k)], wp, T + b.u0); break;
        default: inward<6>(work[static_cast<std::size_t>(k)], wp, T + b.u0); break;
      }
    }
    for (int k = 1; k < n; ++k) {
      const Body& b = bodies[static_cast<std::size_t>(k)];
      const Work* wp = b.parent ? &work[static_cast<std::size_t>(b.parent)] : nullptr;
      switch (b.nu) {
        case 0: weld_outward(work[static_cast<std::size_t>(k)], wp); break;
        case 1: outward<1>(work[static_cast<std::size_t>(k)], wp, udot + b.u0); break;
        case 2: outward<2>(work[static_cast<std::size_t>(k)], wp, udot + b.u0); break;
        case 3: outward<3>(work[static_cast<std::size_t>(k)], wp, udot + b.u0); break;
        case 4: outward<4>(work[static_cast<std::size_t>(k)], wp, udot + b.u0); break;
        case 5: outward<5>(work[static_cast<std::size_t>(k)], wp, udot + b.u0); break;
        default: outward<6>(work[static_cast<std::size_t>(k)], wp, udot + b.u0); break;
      }
    }
  }

  // One body of the inward pass (its P and z complete): D, G, nu; P+ and z+ shifted into the parent.
  template <int NU>
  static void inward(Work& w, Work* wp, const double* T) {
    for (int i = 0; i < 6; ++i) {
      double sum = 0;
      for (int j = 0; j < 6; ++j) sum += w.P[i][j] * w.a[j];
      w.z[i] += sum;
    }
    double PH[NU][6];  // PH[j]: column j of P H
    for (int j = 0; j < NU; ++j)
      for (int i = 0; i < 6; ++i) {
        double sum = 0;
        for (int l = 0; l < 6; ++l) sum += w.P[i][l] * w.H[j][l];
        PH[j][i] = sum;
      }
    // D = H^T P H (SPD): Cholesky L L^T.
    double L[NU][NU] = {};
    for (int i = 0; i < NU; ++i)
      for (int j = 0; j <= i; ++j) {
        double d = 0;
        for (int l = 0; l < 6; ++l) d += w.H[i][l] * PH[j][l];
        for (int l = 0; l < j; ++l) d -= L[i][l] * L[j][l];
        L[i][j] = i == j ? std::sqrt(d) : d / L[j][j];
      }
    auto solveD = [&](double* x) {  // x := D^-1 x
      for (int i = 0; i < NU; ++i) {
        for (int l = 0; l < i; ++l) x[i] -= L[i][l] * x[l];
        x[i] /= L[i][i];
      }
      for (int i = NU - 1; i >= 0; --i) {
        for (int l = i + 1; l < NU; ++l) x[i] -= L[l][i] * x[l];
        x[i] /= L[i][i];
      }
    };
    // G = P H D^-1: row i of G solves D g = row i of P H.
    for (int i = 0; i < 6; ++i) {
      double g[NU];
      for (int j = 0; j < NU; ++j) g[j] = PH[j][i];
      solveD(g);
      for (int j = 0; j < NU; ++j) w.G[j][i] = g[j];
    }
    // eps = T - H^T z; nu = D^-1 eps; z+ = z + G eps.
    double eps[NU];
    for (int j = 0; j < NU; ++j) {
      double d = 0;
      for (int l = 0; l < 6; ++l) d += w.H[j][l] * w.z[l];
      eps[j] = T[j] - d;
      w.nu[j] = eps[j];
    }
    solveD(w.nu);
    if (!wp) return;
    double zp[6], Pp[6][6];
    for (int i = 0; i < 6; ++i) {
      zp[i] = w.z[i];
      for (int j = 0; j < NU; ++j) zp[i] += w.G[j][i] * eps[j];
    }
    for (int i = 0; i < 6; ++i)
      for (int l = 0; l < 6; ++l) {
        double d = w.P[i][l];
        for (int j = 0; j < NU; ++j) d -= w.G[j][i] * PH[j][l];
        Pp[i][l] = d;
      }
    to_parent(w.r, zp, Pp, *wp);
  }
  // A Weld (no mobility): P+ = P, z+ = z (= P a + b - F + the children's).
  static void weld_inward(Work& w, Work* wp) {
    for (int i = 0; i < 6; ++i) {
      double sum = 0;
      for (int j = 0; j < 6; ++j) sum += w.P[i][j] * w.a[j];
      w.z[i] += sum;
    }
    if (wp) to_parent(w.r, w.z, w.P, *wp);
  }
  static void weld_outward(Work& w, const Work* wp) {
    double Ap[6] = {0, 0, 0, 0, 0, 0};
    if (wp) shift_acc(wp->A, w.r, Ap);
    for (int i = 0; i < 6; ++i) w.A[i] = Ap[i] + w.a[i];
  }
  static void cross3(const double* x, const double* y, double* out) {
    out[0] = x[1] * y[2] - x[2] * y[1];
    out[1] = x[2] * y[0] - x[0] * y[2];
    out[2] = x[0] * y[1] - x[1] * y[0];
  }
  static void shift_acc(const double* A, const double* r, double* Ap) {  // Phi^T A: [alpha; a + alpha x r]
    Ap[0] = A[0], Ap[1] = A[1], Ap[2] = A[2];
    Ap[3] = A[3] + A[1] * r[2] - A[2] * r[1];
    Ap[4] = A[4] + A[2] * r[0] - A[0] * r[2];
    Ap[5] = A[5] + A[0] * r[1] - A[1] * r[0];
  }
  // z_p += Phi z+, P_p += Phi P+ Phi^T (Phi = [[1, [r]], [0, 1]]: from the body origin to the parent's).
  static void to_parent(const double* r, const double* zp, const double (&P)[6][6], Work& wp) {
    double Pp[6][6];
    for (int i = 0; i < 6; ++i)
      for (int l = 0; l < 6; ++l) Pp[i][l] = P[i][l];
    // To the parent origin: Phi = [[1, [r]], [0, 1]]; z_p += Phi z+, P_p += Phi P+ Phi^T.
    wp.z[0] += zp[0] + r[1] * zp[5] - r[2] * zp[4];
    wp.z[1] += zp[1] + r[2] * zp[3] - r[0] * zp[5];
    wp.z[2] += zp[2] + r[0] * zp[4] - r[1] * zp[3];
    for (int i = 3; i < 6; ++i) wp.z[i] += zp[i];
    // Phi P+ (rows 0-2 gain [r] times rows 3-5), then (Phi P+) Phi^T (columns 0-2 gain columns 3-5 times [r]^T).
    for (int l = 0; l < 6; ++l) {
      const double e0 = Pp[3][l], e1 = Pp[4][l], e2 = Pp[5][l];
      Pp[0][l] += r[1] * e2 - r[2] * e1;
      Pp[1][l] += r[2] * e0 - r[0] * e2;
      Pp[2][l] += r[0] * e1 - r[1] * e0;
    }
    for (int i = 0; i < 6; ++i) {
      const double e0 = Pp[i][3], e1 = Pp[i][4], e2 = Pp[i][5];
      Pp[i][0] += r[1] * e2 - r[2] * e1;
      Pp[i][1] += r[2] * e0 - r[0] * e2;
      Pp[i][2] += r[0] * e1 - r[1] * e0;
    }
    for (int i = 0; i < 6; ++i)
      for (int l = 0; l < 6; ++l) wp.P[i][l] += Pp[i][l];
  }

  // One body of the outward pass: A+ = Phi^T A_parent, udot = nu - G^T A+, A = A+ + H udot + a.
  template <int NU>
  static void outward(Work& w, const Work* wp, double* udot) {
    double Ap[6] = {0, 0, 0, 0, 0, 0};
    if (wp) shift_acc(wp->A, w.r, Ap);
    for (int i = 0; i < 6; ++i) w.A[i] = Ap[i] + w.a[i];
    for (int j = 0; j < NU; ++j) {
      double d = w.nu[j];
      for (int l = 0; l < 6; ++l) d -= w.G[j][l] * Ap[l];
      udot[j] = d;
      for (int l = 0; l < 6; ++l) w.A[l] += w.H[j][l] * d;
    }
  }
};

Simulation::Simulation(const OccupantModel& model, const SimTK::State& initial, const IntegratorSettings& s)
    : model_(model), settings_(s) {
  if (!(s.step_s > 0)) throw std::invalid_argument("Simulation: step_s must be > 0");
  const auto& sys = model.system();
  switch (s.method) {
    case IntegratorSettings::Method::semi_explicit_euler:
      aba_ = std::make_unique<Aba>();
      if (!aba_->build(model.matter(), initial)) aba_.reset();
      restore(initial);
      return;
    case IntegratorSettings::Method::rk_merson:
      integ_ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(sys);
      break;
    case IntegratorSettings::Method::verlet:
      integ_ = std::make_unique<SimTK::VerletIntegrator>(sys);
      break;
  }
  integ_->setAccuracy(s.accuracy);
  integ_->setMaximumStepSize(s.step_s);
  integ_->setAllowInterpolation(false);
  integ_->setReturnEveryInternalStep(false);
  integ_->initialize(initial);
}

Simulation::~Simulation() = default;

void Simulation::realize_udot() {
  const auto& sys = model_.system();
  if (!aba_) {
    sys.realize(state_, SimTK::Stage::Acceleration);
    udot_ = state_.getUDot();
    return;
  }
  sys.realize(state_, SimTK::Stage::Dynamics);
  aba_->solve(sys, model_.matter(), state_, contiguous(udot_));
}

void Simulation::euler_step(double h) {
  SimTK::State& s = state_;
  const auto& sys = model_.system();
  s.autoUpdateDiscreteVariables();  // commit the history (e.g. friction) of the step just ended
  // Plain pointers into the State's contiguous arrays: Debian's Simbody (no NDEBUG) checks every
  // Vector element access in an out-of-line call.
  const int nu = s.getNU(), nq = s.getNQ();
  const double* udotp = contiguous(udot_);
  double *up = nullptr, *qp = nullptr;
  if (y_contiguous_) {
    // u1 = u0 + h udot0 in scratch (the state stays valid for N(q0)), then one write access to
    // y = [q u z] (one stage invalidation instead of two).
    const double* u0 = nu ? &s.getU()[0] : nullptr;
    double* u1 = contiguous(u1_);
    for (int i = 0; i < nu; ++i) u1[i] = u0[i] + h * udotp[i];
    if (has_quaternions_) model_.matter().multiplyByN(s, false, u1_, qdot_);
    qp = contiguous(s.updY());
    up = qp + nq;
    for (int i = 0; i < nu; ++i) up[i] = u1[i];
  } else {
    SimTK::Vector& u = s.updU();  // invalidates Velocity; Position (for N(q0)) stays valid
    up = contiguous(u);
    for (int i = 0; i < nu; ++i) up[i] += h * udotp[i];
    if (has_quaternions_) model_.matter().multiplyByN(s, false, u, qdot_);
    qp = contiguous(s.updQ());
  }
  if (has_quaternions_) {
    const double* qdotp = contiguous(qdot_);
    for (int i = 0; i < nq; ++i) qp[i] += h * qdotp[i];
  } else {
    for (int i = 0; i < nq; ++i) qp[i] += h * up[i];  // every mobilizer has qdot = u
  }
  s.updTime() += h;
  if (has_quaternions_) {
    sys.realize(s, SimTK::Stage::Time);
    model_.matter().normalizeQuaternions(s);
  }
  realize_udot();
  const double* a = contiguous(udot_);
  double sum = 0;
  for (int i = 0; i < nu; ++i) sum += a[i] * a[i];
  if (!std::isfinite(sum))
    throw std::runtime_error("Simulation: non-finite accelerations at t = " + std::to_string(s.getTime()) + " s");
  ++steps_;
}

void Simulation::advance_to(double t) {
  if (!integ_) {
    const double h = settings_.step_s;
    while (state_.getTime() < t - 1e-14) {
      const double left = t - state_.getTime();
      if (left <= h * (1 + 1e-9)) {  // last step: land on t exactly
        euler_step(left);
        state_.updTime() = t;
        realize_udot();
      } else {
        euler_step(h);
      }
    }
    return;
  }
  while (integ_->getTime() < t - 1e-14) {
    const auto status = integ_->stepTo(t);
    if (status == SimTK::Integrator::EndOfSimulation || status == SimTK::Integrator::InvalidSuccessfulStepStatus)
      throw std::runtime_error("Simulation: integration failed at t = " + std::to_string(integ_->getTime()) + " s");
  }
}

void Simulation::step() {
  if (!integ_) {
    euler_step(settings_.step_s);
    return;
  }
  const double t = integ_->getTime();
  integ_->stepTo(t + settings_.step_s);
}

const SimTK::State& Simulation::state() const {
  if (integ_) return integ_->getState();
  model_.system().realize(state_, SimTK::Stage::Acceleration);  // (Simbody's udot; no-op if done)
  return state_;
}
double Simulation::time_s() const { return integ_ ? integ_->getTime() : state_.getTime(); }
void Simulation::restore(const SimTK::State& s) {
  if (integ_) {
    integ_->initialize(s);
    return;
  }
  state_ = s;
  has_quaternions_ = model_.matter().getNumQuaternionsInUse(state_) > 0;
  if (has_quaternions_) {
    model_.system().realize(state_, SimTK::Stage::Time);
    model_.matter().normalizeQuaternions(state_);
  }
  qdot_.resize(state_.getNQ());
  udot_.resize(state_.getNU());
  u1_.resize(state_.getNU());
  // y = [q u z] in one array (Simbody's layout; checked, else q and u are written separately).
  const int nq = state_.getNQ(), nu = state_.getNU();
  const SimTK::Vector& y = state_.getY();
  y_contiguous_ = y.size() > 0 && y.hasContiguousData() && nq > 0 && nu > 0 && &y[0] == &state_.getQ()[0] &&
                  &y[nq] == &state_.getU()[0] && state_.getQ().hasContiguousData() && state_.getU().hasContiguousData();
  realize_udot();
}
long Simulation::steps_taken() const { return integ_ ? integ_->getNumStepsTaken() : steps_; }

}  // namespace occusim::multibody
