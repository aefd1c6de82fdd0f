#include "sim/kicks.hpp"

#include "sim/kernel.hpp"

namespace gs {
namespace {

// kKicks half kicks with the same forces (1: kick_drift; 2: the last step's second and the
// next step's first), then the drift and the skin criterion (kCheck) or the speed test. The
// arrays are __restrict parameters: GCC ignores __restrict on struct members and would not
// vectorise. Without kCheck, x_ref and y_ref are not read: 16 bytes per grain less to stream.
template <int kKicks, bool kCheck>
[[gnu::always_inline]] inline unsigned kicks_and_drift(
    double* __restrict x, double* __restrict y, double* __restrict vx, double* __restrict vy, double* __restrict om,
    const double* __restrict fx, const double* __restrict fy, const double* __restrict tq, const double* __restrict m,
    const double* __restrict in, const double* __restrict r, double* __restrict rw, const double* __restrict x_ref,
    const double* __restrict y_ref, std::size_t k0, std::size_t k1, double dt, double W, double limit,
    double near_limit, double speed2) {
  const double half = 0.5 * dt, hw = 0.5 * W;
  int moved = 0, near = 0, fast = 0;
  for (std::size_t k = k0; k < k1; ++k) {
    const double ax = half * fx[k] / m[k], ay = half * fy[k] / m[k], aw = half * tq[k] / in[k];
    double u = vx[k], v = vy[k], w = om[k];
    for (int kick = 0; kick < kKicks; ++kick) {
      u = u + ax;
      v = v + ay;
      w = w + aw;
    }
    vx[k] = u;
    vy[k] = v;
    om[k] = w;
    rw[k] = r[k] * w;
    double xn = x[k] + dt * u;
    xn = xn < 0.0 ? xn + W : xn;
    xn = xn >= W ? xn - W : xn;  // also catches -tiny + W rounding up to W
    const double yn = y[k] + dt * v;
    x[k] = xn;
    y[k] = yn;
    if constexpr (kCheck) {
      double dx = xn - x_ref[k];  // minimum image, as in needs_rebuild
      dx = dx > hw ? dx - W : dx;
      dx = dx < -hw ? dx + W : dx;
      const double dy = yn - y_ref[k];
      const double d2 = dx * dx + dy * dy;
      moved |= d2 > limit;
      near |= d2 > near_limit;
    } else {
      fast |= u * u + v * v > speed2;  // this step moved the grain by dt |(u, v)|
    }
  }
  if constexpr (kCheck) return kDriftChecked | (moved != 0 ? kDriftMoved : 0u) | (near != 0 ? kDriftNear : 0u);
  return fast != 0 ? kDriftFast : 0u;
}

#define GS_DRIFT_ARGS(a)                                                                                             \
  a.x, a.y, a.vx, a.vy, a.omega, a.fx, a.fy, a.torque, a.mass, a.inertia, a.radius, a.r_omega, a.x_ref, a.y_ref, k0, \
      k1, a.dt, a.width, a.limit, a.near, a.speed2

[[gnu::always_inline]] inline unsigned kick_drift_body(const DriftArrays& a, std::size_t k0, std::size_t k1) {
  return a.check ? kicks_and_drift<1, true>(GS_DRIFT_ARGS(a)) : kicks_and_drift<1, false>(GS_DRIFT_ARGS(a));
}
[[gnu::always_inline]] inline unsigned kick_kick_drift_body(const DriftArrays& a, std::size_t k0, std::size_t k1) {
  return a.check ? kicks_and_drift<2, true>(GS_DRIFT_ARGS(a)) : kicks_and_drift<2, false>(GS_DRIFT_ARGS(a));
}
#undef GS_DRIFT_ARGS

[[gnu::always_inline]] inline void half_kick_body(double* __restrict vx, double* __restrict vy, double* __restrict om,
                                                  const double* __restrict fx, const double* __restrict fy,
                                                  const double* __restrict tq, const double* __restrict m,
                                                  const double* __restrict in, std::size_t k0, std::size_t k1,
                                                  double half) {
  for (std::size_t k = k0; k < k1; ++k) {
    vx[k] += half * fx[k] / m[k];
    vy[k] += half * fy[k] / m[k];
    om[k] += half * tq[k] / in[k];
  }
}

}  // namespace

unsigned kick_drift(const DriftArrays& a, std::size_t k0, std::size_t k1) {
  return Kernel<&kick_drift_body>::run(a, k0, k1);
}
unsigned kick_kick_drift(const DriftArrays& a, std::size_t k0, std::size_t k1) {
  return Kernel<&kick_kick_drift_body>::run(a, k0, k1);
}
void half_kick(double* vx, double* vy, double* omega, const double* fx, const double* fy, const double* torque,
               const double* mass, const double* inertia, std::size_t k0, std::size_t k1, double half) {
  Kernel<&half_kick_body>::run(vx, vy, omega, fx, fy, torque, mass, inertia, k0, k1, half);
}

}  // namespace gs
