// ARKODE ERKStep and CVODE Adams advancing the granular system (see sundials_integrators.hpp).
#include "sim/sundials_integrators.hpp"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "sim/contact_law.hpp"
#include "sim/parallel.hpp"
#include "sim/neighbors.hpp"
#include "sim/forces.hpp"

namespace gs {
namespace {

// Internal steps allowed within one time step before the solver is declared stuck.
constexpr long kMaxInternalSteps = 200000;
// Error-test failures allowed within one internal step: a contact that opens, closes or starts
// to slide inside a step makes the first tries fail until the step resolves the kink.
constexpr int kMaxErrorTestFailures = 30;
// Relative change of a wall's velocity below which it is the same prescribed motion (the
// protocol's positions H0 (1 - eps k / n) differ from step to step by round-off).
constexpr double kSameWallSpeed = 1e-9;
// First internal step after a fresh start, in units of t_c.
constexpr double kFirstStepFraction = 1e-4;
// ARK_TSTOP_RETURN == CV_TSTOP_RETURN: the step ended on the stop time.
constexpr int kStopReturn = 1;
static_assert(ARK_TSTOP_RETURN == kStopReturn && CV_TSTOP_RETURN == kStopReturn);

bool same_speed(double a, double b) {
  return std::fabs(a - b) <= kSameWallSpeed * std::fmax(std::fabs(a), std::fabs(b));
}

// Layout of the ODE state for n grains and m listed pairs: seven blocks of n (ux, uy, vx, vy,
// omega, bottom-wall spring, top-wall spring), then the m pair springs.
struct Layout {
  std::size_t n = 0, m = 0;
  std::size_t size() const { return 7 * n + m; }
  std::size_t ux() const { return 0; }
  std::size_t uy() const { return n; }
  std::size_t vx() const { return 2 * n; }
  std::size_t vy() const { return 3 * n; }
  std::size_t omega() const { return 4 * n; }
  std::size_t bottom() const { return 5 * n; }
  std::size_t top() const { return 6 * n; }
  std::size_t pair() const { return 7 * n; }
};

// The common machinery; a concrete stepper supplies the solver calls.
class OdeStepper : public Integrator {
 public:
  explicit OdeStepper(const Config::Integrator& settings) : settings_(settings) {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw IntegratorFailure("SUNDIALS: cannot create a context");
  }
  ~OdeStepper() override {
    release();
    SUNContext_Free(&ctx_);
  }
  OdeStepper(const OdeStepper&) = delete;
  OdeStepper& operator=(const OdeStepper&) = delete;

  IntegratorMethod method() const override { return settings_.method; }
  void step(System& s, double y_bottom_next, double y_top_next) override;

 protected:
  // Create the solver at t0 from y_ (tolerances atol_, step bound h_max_, user data this).
  virtual void create(double t0) = 0;
  virtual void destroy() = 0;
  // Restart the existing solver at t from y_ (same length), first step h.
  virtual void restart(double t, double h) = 0;
  // One internal step towards tout (ONE_STEP mode); returns the solver's flag.
  virtual int one_step(double tout, double* t_reached) = 0;
  // The solver does not step beyond t.
  virtual void set_stop_time(double t) = 0;
  virtual double last_step() = 0;
  virtual long rejections() = 0;  // error-test (and corrector) failures since create
  virtual const char* solver_name() const = 0;

  static int rhs(double t, N_Vector y, N_Vector ydot, void* user);
  static void on_error(int code, const char* module, const char* function, char* msg, void* user);

  Config::Integrator settings_;
  SUNContext ctx_ = nullptr;
  void* mem_ = nullptr;
  N_Vector y_ = nullptr, atol_ = nullptr;
  double h_max_ = 0.0, h_first_ = 0.0;
  std::string error_;

  [[noreturn]] void fail(const char* what, int flag);

 private:
  void reset(System& s, double v_bottom, double v_top);
  void release();
  void unpack(const double* y, double t);
  bool project_slip_onsets(bool evaluate);

  System* sys_ = nullptr;
  Layout layout_;
  SpringRates rates_;
  std::vector<double> x0_, y0_;  // positions at the reset: the origin of the displacements
  // The prescribed motion and the state the solver was started for.
  double t0_ = 0.0, wall_bottom0_ = 0.0, wall_top0_ = 0.0, v_bottom_ = 0.0, v_top_ = 0.0, mu_ = 0.0;
  double t_solver_ = 0.0;  // where the solver's own step has reached
  std::int64_t step_ = -1, rebuilds_ = -1;
  long rejections_counted_ = 0;
};

void OdeStepper::release() {
  if (mem_) destroy();
  mem_ = nullptr;
  for (N_Vector* v : {&y_, &atol_})
    if (*v) {
      N_VDestroy(*v);
      *v = nullptr;
    }
}

void OdeStepper::fail(const char* what, int flag) {
  std::string msg = std::string(solver_name()) + ": " + what + " failed (flag " + std::to_string(flag) + ")";
  if (!error_.empty()) msg += ": " + error_;
  throw IntegratorFailure(msg);
}

void OdeStepper::on_error(int code, const char* module, const char* function, char* msg, void* user) {
  auto* self = static_cast<OdeStepper*>(user);
  if (code < 0) self->error_ = std::string(module) + "/" + function + ": " + msg;
}

// A fresh solver from the System's state: every restart is the same procedure and carries
// nothing from before (no step size, no history), so a run resumed from a checkpoint (where
// the runner rebuilds the neighbour list, which restarts the solver) continues exactly like
// the uninterrupted one.
void OdeStepper::reset(System& s, double v_bottom, double v_top) {
  release();
  sys_ = &s;
  const Grains& g = s.grains;
  layout_ = {g.size(), s.pairs.size()};
  const Layout& L = layout_;
  x0_.assign(g.x.begin(), g.x.end());
  y0_.assign(g.y.begin(), g.y.end());
  t0_ = s.time;
  t_solver_ = s.time;
  wall_bottom0_ = s.walls.y_bottom;
  wall_top0_ = s.walls.y_top;
  v_bottom_ = v_bottom;
  v_top_ = v_top;
  mu_ = s.mu;
  step_ = s.step;
  rebuilds_ = s.rebuilds;
  rejections_counted_ = 0;
  error_.clear();

  const auto n = static_cast<sunindextype>(L.size());
  y_ = N_VNew_Serial(n, ctx_);
  atol_ = N_VNew_Serial(n, ctx_);
  double* y = N_VGetArrayPointer(y_);
  for (std::size_t k = 0; k < L.n; ++k) {
    y[L.ux() + k] = 0.0;
    y[L.uy() + k] = 0.0;
    y[L.vx() + k] = g.vx[k];
    y[L.vy() + k] = g.vy[k];
    y[L.omega() + k] = g.omega[k];
    y[L.bottom() + k] = g.wall_spring_bottom[k];
    y[L.top() + k] = g.wall_spring_top[k];
  }
  for (std::size_t p = 0; p < L.m; ++p) y[L.pair() + p] = s.pairs.spring[p];

  // Absolute tolerances in the system's own units: lengths Rav, time t_c.
  const double tc = contact_time_of(s);
  const double length = s.model.mean_radius, a = settings_.absolute_tolerance;
  double* w = N_VGetArrayPointer(atol_);
  for (std::size_t k = 0; k < 2 * L.n; ++k) w[k] = a * length;                 // displacements
  for (std::size_t k = 2 * L.n; k < 4 * L.n; ++k) w[k] = a * length / tc;      // velocities
  for (std::size_t k = 4 * L.n; k < 5 * L.n; ++k) w[k] = a / tc;               // spins
  for (std::size_t k = 5 * L.n; k < L.size(); ++k) w[k] = a * length;          // springs
  h_max_ = settings_.max_step_fraction * tc;
  // The solvers' own first-step estimate is ~1e-17 s here (accelerations of 1e8 m/s^2 against
  // tight velocity tolerances) and costs a dozen steps to grow out of; the error test shrinks a
  // first step that is too large just as well.
  h_first_ = std::min(kFirstStepFraction * tc, h_max_);

  create(t0_);
  ++stats_.resets;
}

void OdeStepper::unpack(const double* y, double t) {
  System& s = *sys_;
  Grains& g = s.grains;
  const Layout& L = layout_;
  const double W = s.walls.width;
  parallel_for(L.n, [&](std::size_t k) {
    double x = x0_[k] + y[L.ux() + k];
    if (x < 0.0) x += W;
    if (x >= W) x -= W;
    g.x[k] = x;
    g.y[k] = y0_[k] + y[L.uy() + k];
    g.vx[k] = y[L.vx() + k];
    g.vy[k] = y[L.vy() + k];
    g.omega[k] = y[L.omega() + k];
    g.wall_spring_bottom[k] = y[L.bottom() + k];
    g.wall_spring_top[k] = y[L.top() + k];
  });
  for (std::size_t p = 0; p < L.m; ++p) s.pairs.spring[p] = y[L.pair() + p];
  s.walls.y_bottom = wall_bottom0_ + v_bottom_ * (t - t0_);
  s.walls.y_top = wall_top0_ + v_top_ * (t - t0_);
  s.walls.v_bottom = v_bottom_;
  s.walls.v_top = v_top_;
}

// Verlet's law puts the spring on the Coulomb limit at once when the dashpot tips a sticking
// contact over it (contact_law.hpp: s = -ft / kt after s += vt dt); the rate form cannot jump.
// So after every internal step the contacts found in Load mode at the step's end get that same
// reset, and the solver restarts from the projected state (a one-step restart for ARKODE, an
// order-1 restart for CVODE). Returns whether any spring moved.
bool OdeStepper::project_slip_onsets(bool evaluate) {
  System& s = *sys_;
  if (s.mu == 0.0) return false;  // no Coulomb limit to be put on
  double* y = N_VGetArrayPointer(y_);
  if (evaluate) {
    unpack(y, t_solver_);
    compute_forces_and_spring_rates(s, rates_);
    ++stats_.rhs_evaluations;
  }
  const Layout& L = layout_;
  const double kt = s.model.kt;
  const double* w = N_VGetArrayPointer(atol_);
  const double rtol = settings_.relative_tolerance;
  const auto load = static_cast<std::uint8_t>(SpringMode::Load);
  std::int64_t moved = 0;
  // A spring inside the limit by less than the error test's tolerance is where integration
  // error left a tracking spring (Load then brings it back at the rate vt): not an onset.
  const auto project = [&](std::size_t at, double ft, double& spring) {
    const double target = -ft / kt;
    if (std::fabs(target - y[at]) <= 10.0 * (rtol * std::fabs(target) + w[at])) return;
    y[at] = spring = target;
    ++moved;
  };
  Grains& g = s.grains;
  for (std::size_t p = 0; p < L.m; ++p)
    if (rates_.pair_mode[p] == load) project(L.pair() + p, s.pairs.ft[p], s.pairs.spring[p]);
  for (std::size_t k = 0; k < L.n; ++k) {
    if (rates_.bottom_mode[k] == load) project(L.bottom() + k, s.wall.ft_bottom[k], g.wall_spring_bottom[k]);
    if (rates_.top_mode[k] == load) project(L.top() + k, s.wall.ft_top[k], g.wall_spring_top[k]);
  }
  stats_.projections += moved;
  return moved > 0;
}

int OdeStepper::rhs(double t, N_Vector yv, N_Vector ydotv, void* user) {
  auto* self = static_cast<OdeStepper*>(user);
  const double* y = N_VGetArrayPointer(yv);
  double* f = N_VGetArrayPointer(ydotv);
  self->unpack(y, t);
  System& s = *self->sys_;
  compute_forces_and_spring_rates(s, self->rates_);
  ++self->stats_.rhs_evaluations;
  const Grains& g = s.grains;
  const Layout& L = self->layout_;
  const SpringRates& r = self->rates_;
  parallel_for(L.n, [&](std::size_t k) {
    f[L.ux() + k] = y[L.vx() + k];
    f[L.uy() + k] = y[L.vy() + k];
    f[L.vx() + k] = g.fx[k] / g.mass[k];
    f[L.vy() + k] = g.fy[k] / g.mass[k];
    f[L.omega() + k] = g.torque[k] / g.inertia[k];
    f[L.bottom() + k] = r.bottom[k];
    f[L.top() + k] = r.top[k];
  });
  for (std::size_t p = 0; p < L.m; ++p) f[L.pair() + p] = r.pair[p];
  return 0;
}

void OdeStepper::step(System& s, double y_bottom_next, double y_top_next) {
  const double dt = s.model.dt;
  const double vb = (y_bottom_next - s.walls.y_bottom) / dt;
  const double vt = (y_top_next - s.walls.y_top) / dt;
  // Restart where the right-hand side jumps or the state was changed from outside.
  const bool same = mem_ && sys_ == &s && step_ == s.step && rebuilds_ == s.rebuilds && mu_ == s.mu &&
                    layout_.n == s.grains.size() && layout_.m == s.pairs.size() && same_speed(vb, v_bottom_) &&
                    same_speed(vt, v_top_);
  if (!same) reset(s, vb, vt);

  // Internal steps up to t + dt, landing on it exactly (a stop time): the output needs no
  // interpolation, and a restart never leaves an output behind it.
  const double tout = static_cast<double>(s.step + 1) * dt;
  set_stop_time(tout);
  double h_last = h_first_;
  for (long k = 0; t_solver_ < tout; ++k) {
    if (k == kMaxInternalSteps) {
      error_ = "more than " + std::to_string(kMaxInternalSteps) + " internal steps in one time step";
      fail("the step", -1);
    }
    const int flag = one_step(tout, &t_solver_);
    if (flag < 0) fail("the step", flag);
    if (flag == kStopReturn) t_solver_ = tout;
    const double h = last_step();
    stats_.add_step(h);
    const long r = rejections();
    stats_.rejected += r - rejections_counted_;
    rejections_counted_ = r;
    h_last = h;
    // Slip onsets at the end of an inner step; the last step's are found by the output's forces.
    if (t_solver_ < tout && project_slip_onsets(true)) {
      restart(t_solver_, h);
      set_stop_time(tout);
      rejections_counted_ = rejections();
      ++stats_.restarts;
    }
  }

  // The state at t + dt, its forces, and the walls exactly where the protocol puts them.
  unpack(N_VGetArrayPointer(y_), tout);
  s.walls.v_bottom = vb;
  s.walls.v_top = vt;
  s.walls.y_bottom = y_bottom_next;
  s.walls.y_top = y_top_next;
  compute_forces_and_spring_rates(s, rates_);
  ++stats_.rhs_evaluations;
  if (project_slip_onsets(false)) {  // a projection moves springs, not forces
    restart(tout, h_last);
    rejections_counted_ = rejections();
    ++stats_.restarts;
  }
  ++s.step;
  s.time = static_cast<double>(s.step) * dt;
  // The skin criterion, as in Verlet's step; the solver restarts from the new list next step.
  if (needs_rebuild(s)) build_neighbors(s);
  step_ = s.step;
  rebuilds_ = s.rebuilds;
}

// ------------------------------------------------------------------------------------------

class ArkodeStepper final : public OdeStepper {
 public:
  using OdeStepper::OdeStepper;
  ~ArkodeStepper() override { ArkodeStepper::destroy(); }
  std::string description() const override { return "ARKODE ERKStep, Dormand-Prince 5(4)" + tolerances(); }

 protected:
  void create(double t0) override {
    mem_ = ERKStepCreate(&OdeStepper::rhs, t0, y_, ctx_);
    if (!mem_) fail("ERKStepCreate", -1);
    check(ERKStepSetUserData(mem_, this), "ERKStepSetUserData");
    check(ERKStepSetErrHandlerFn(mem_, &OdeStepper::on_error, this), "ERKStepSetErrHandlerFn");
    check(ERKStepSetTableNum(mem_, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
    check(ERKStepSVtolerances(mem_, settings_.relative_tolerance, atol_), "ERKStepSVtolerances");
    check(ERKStepSetMaxStep(mem_, h_max_), "ERKStepSetMaxStep");
    check(ERKStepSetInitStep(mem_, h_first_), "ERKStepSetInitStep");
    check(ERKStepSetMaxErrTestFails(mem_, kMaxErrorTestFailures), "ERKStepSetMaxErrTestFails");
  }
  void destroy() override {
    if (mem_) ERKStepFree(&mem_);
    mem_ = nullptr;
  }
  void restart(double t, double h) override {
    check(ERKStepReInit(mem_, &OdeStepper::rhs, t, y_), "ERKStepReInit");
    check(ERKStepSetInitStep(mem_, h), "ERKStepSetInitStep");
  }
  int one_step(double tout, double* t) override {
    return ERKStepEvolve(mem_, tout, y_, t, ARK_ONE_STEP);
  }
  void set_stop_time(double t) override { check(ERKStepSetStopTime(mem_, t), "ERKStepSetStopTime"); }
  double last_step() override {
    double h = 0.0;
    ERKStepGetLastStep(mem_, &h);
    return h;
  }
  long rejections() override {
    long n = 0;
    ERKStepGetNumErrTestFails(mem_, &n);
    return n;
  }
  const char* solver_name() const override { return "ARKODE"; }

 private:
  void check(int flag, const char* what) {
    if (flag < 0) fail(what, flag);
  }
  std::string tolerances() const {
    char buf[160];
    std::snprintf(buf, sizeof buf, ", rtol %g, atol %g, h_max %g t_c", settings_.relative_tolerance,
                  settings_.absolute_tolerance, settings_.max_step_fraction);
    return buf;
  }
};

class CvodeStepper final : public OdeStepper {
 public:
  using OdeStepper::OdeStepper;
  ~CvodeStepper() override { CvodeStepper::destroy(); }
  std::string description() const override {
    char buf[200];
    std::snprintf(buf, sizeof buf, "CVODE Adams-Moulton (orders 1-12, fixed-point corrector), rtol %g, atol %g, h_max %g t_c",
                  settings_.relative_tolerance, settings_.absolute_tolerance, settings_.max_step_fraction);
    return buf;
  }

 protected:
  void create(double t0) override {
    mem_ = CVodeCreate(CV_ADAMS, ctx_);
    if (!mem_) fail("CVodeCreate", -1);
    check(CVodeInit(mem_, &OdeStepper::rhs, t0, y_), "CVodeInit");
    check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    check(CVodeSetErrHandlerFn(mem_, &OdeStepper::on_error, this), "CVodeSetErrHandlerFn");
    check(CVodeSVtolerances(mem_, settings_.relative_tolerance, atol_), "CVodeSVtolerances");
    nls_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
    if (!nls_) fail("SUNNonlinSol_FixedPoint", -1);
    check(CVodeSetNonlinearSolver(mem_, nls_), "CVodeSetNonlinearSolver");
    check(CVodeSetMaxStep(mem_, h_max_), "CVodeSetMaxStep");
    check(CVodeSetInitStep(mem_, h_first_), "CVodeSetInitStep");
    check(CVodeSetMaxErrTestFails(mem_, kMaxErrorTestFailures), "CVodeSetMaxErrTestFails");
    check(CVodeSetMaxConvFails(mem_, kMaxErrorTestFailures), "CVodeSetMaxConvFails");
  }
  void restart(double t, double h) override {
    check(CVodeReInit(mem_, t, y_), "CVodeReInit");
    check(CVodeSetInitStep(mem_, h), "CVodeSetInitStep");
  }
  void destroy() override {
    if (mem_) CVodeFree(&mem_);
    mem_ = nullptr;
    if (nls_) SUNNonlinSolFree(nls_);
    nls_ = nullptr;
  }
  int one_step(double tout, double* t) override {
    return CVode(mem_, tout, y_, t, CV_ONE_STEP);
  }
  void set_stop_time(double t) override { check(CVodeSetStopTime(mem_, t), "CVodeSetStopTime"); }
  double last_step() override {
    double h = 0.0;
    CVodeGetLastStep(mem_, &h);
    return h;
  }
  long rejections() override {
    long e = 0, c = 0;
    CVodeGetNumErrTestFails(mem_, &e);
    CVodeGetNumNonlinSolvConvFails(mem_, &c);
    return e + c;
  }
  const char* solver_name() const override { return "CVODE"; }

 private:
  void check(int flag, const char* what) {
    if (flag < 0) fail(what, flag);
  }
  SUNNonlinearSolver nls_ = nullptr;
};

}  // namespace

std::unique_ptr<Integrator> make_sundials_integrator(const Config::Integrator& settings) {
  if (settings.method == IntegratorMethod::Arkode) return std::make_unique<ArkodeStepper>(settings);
  if (settings.method == IntegratorMethod::Cvode) return std::make_unique<CvodeStepper>(settings);
  throw std::invalid_argument("make_sundials_integrator: not a SUNDIALS method");
}

}  // namespace gs
