"""C source of the batched IK driver: projected Levenberg-Marquardt with seeded restarts.

The driver is compiled together with a CasADi-generated function ``resjac(z, p, c) ->
(e, J)`` (residual and dense Jacobian, see :mod:`casadi_models.ik`). The Python side
puts ``#define`` lines for the sizes above this text:

``NQ`` joints, ``NF`` free target variables, ``NZ = NQ + NF``, ``NE`` residuals (3
position rows first, then rotation rows), ``NC`` target parameters, ``SZ_ARG``,
``SZ_RES``, ``SZ_IW``, ``SZ_W`` (CasADi work sizes) and ``ROT_NORM``: the rotation error
is ``2 asin(|e_rot| / ROT_NORM)`` (sqrt(8) for a rotation-matrix residual, whose
Frobenius norm is sqrt(8) sin(angle/2); 2 for a unit-vector residual).

Each target is independent (OpenMP over the batch); its random restarts draw from a
splitmix64 stream keyed by (seed, target index), or from the start state the caller gives
per row, so results do not depend on the number of threads. Each row may have its own
design vector and joint limits (``p_stride``, ``q_stride``: 0 for one shared design), so one
call serves targets of many candidate designs.
"""

C_SOURCE = r"""
#include <math.h>
#include <stdint.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

typedef struct {
  int max_iter;      /* LM iterations per start */
  int restarts;      /* extra seeded starts, used only after a failure */
  double tol_pos;    /* success: position error [m] at most this */
  double tol_rot;    /* success: rotation error [rad] at most this */
  double polish;     /* iterate until errors are below polish * tol */
  double w_rot;      /* weight of the rotation rows relative to metres */
  double mu0;        /* initial damping factor */
} ik_opts;

static uint64_t splitmix64(uint64_t *s) {
  uint64_t z = (*s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

static double uniform01(uint64_t *s) { return (double)(splitmix64(s) >> 11) * (1.0 / 9007199254740992.0); }

/* Residual e (NE) and Jacobian J (NE x NZ, column-major) at z; rotation rows weighted. */
static int evaluate(const double *z, const double *p, const double *c, double w_rot,
                    double *e, double *J, casadi_int *iw, double *w) {
  const double *arg[SZ_ARG > 3 ? SZ_ARG : 3];
  double *res[SZ_RES > 2 ? SZ_RES : 2];
  memset(arg, 0, sizeof(arg));
  memset(res, 0, sizeof(res));
  arg[0] = z; arg[1] = p; arg[2] = c;
  res[0] = e; res[1] = J;
  if (resjac(arg, res, iw, w, 0)) return 1;
  if (w_rot != 1.0) {
    for (int r = 3; r < NE; ++r) {
      e[r] *= w_rot;
      for (int j = 0; j < NZ; ++j) J[r + NE * j] *= w_rot;
    }
  }
  for (int r = 0; r < NE; ++r) if (!isfinite(e[r])) return 1;
  return 0;
}

static double cost_of(const double *e) {
  double s = 0.0;
  for (int r = 0; r < NE; ++r) s += e[r] * e[r];
  return 0.5 * s;
}

/* True errors from the (weighted) residual: position [m], rotation [rad]. */
static void errors_of(const double *e, double w_rot, double *pe, double *re) {
  *pe = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  *re = 0.0;
#if NE > 3
  double s = 0.0;
  for (int r = 3; r < NE; ++r) s += e[r] * e[r];
  s = sqrt(s) / (w_rot * ROT_NORM);
  *re = 2.0 * asin(s < 1.0 ? s : 1.0);
#endif
}

/* In-place Cholesky solve of A x = b (A NZ x NZ, symmetric positive definite). */
static int cholesky_solve(double *A, double *b) {
  for (int j = 0; j < NZ; ++j) {
    double d = A[j * NZ + j];
    for (int k = 0; k < j; ++k) d -= A[j * NZ + k] * A[j * NZ + k];
    if (!(d > 0.0)) return 1;
    d = sqrt(d);
    A[j * NZ + j] = d;
    for (int i = j + 1; i < NZ; ++i) {
      double s = A[i * NZ + j];
      for (int k = 0; k < j; ++k) s -= A[i * NZ + k] * A[j * NZ + k];
      A[i * NZ + j] = s / d;
    }
  }
  for (int i = 0; i < NZ; ++i) {
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= A[i * NZ + k] * b[k];
    b[i] = s / A[i * NZ + i];
  }
  for (int i = NZ - 1; i >= 0; --i) {
    double s = b[i];
    for (int k = i + 1; k < NZ; ++k) s -= A[k * NZ + i] * b[k];
    b[i] = s / A[i * NZ + i];
  }
  return 0;
}

/* One projected LM run from z (clamped into [lo, hi]). Returns 1 on success. */
static int lm_run(double *z, const double *lo, const double *hi, const double *p, const double *c,
                  const ik_opts *o, double *e, double *J, int *iters, double *cost_out,
                  casadi_int *iw, double *w) {
  double et[NE], Jt[NE * NZ], zt[NZ], g[NZ], A[NZ * NZ], dz[NZ];
  int fixed[NZ];
  double pe, re;
  const double tp = o->polish * o->tol_pos, tr = o->polish * o->tol_rot;
  for (int i = 0; i < NZ; ++i) z[i] = z[i] < lo[i] ? lo[i] : (z[i] > hi[i] ? hi[i] : z[i]);
  if (evaluate(z, p, c, o->w_rot, e, J, iw, w)) { *cost_out = INFINITY; return 0; }
  double cost = cost_of(e), mu = o->mu0;
  int it, stall = 0;
  for (it = 0; it < o->max_iter; ++it) {
    errors_of(e, o->w_rot, &pe, &re);
    if (pe <= tp && re <= tr) break;
    /* g = J^T e, A = J^T J */
    for (int i = 0; i < NZ; ++i) {
      const double *Ji = J + NE * i;
      double s = 0.0;
      for (int r = 0; r < NE; ++r) s += Ji[r] * e[r];
      g[i] = s;
      for (int k = 0; k <= i; ++k) {
        const double *Jk = J + NE * k;
        double h = 0.0;
        for (int r = 0; r < NE; ++r) h += Ji[r] * Jk[r];
        A[i * NZ + k] = h;
        A[k * NZ + i] = h;
      }
    }
    /* Active set: a variable on a bound whose descent direction points outwards is held. */
    for (int i = 0; i < NZ; ++i)
      fixed[i] = (z[i] <= lo[i] && g[i] > 0.0) || (z[i] >= hi[i] && g[i] < 0.0);
    /* Damping proportional to the cost: heavy far away, Gauss-Newton near a solution. */
    double lambda = mu * cost + 1e-12;
    for (int i = 0; i < NZ; ++i) {
      if (fixed[i]) {
        for (int k = 0; k < NZ; ++k) { A[i * NZ + k] = 0.0; A[k * NZ + i] = 0.0; }
        A[i * NZ + i] = 1.0;
        dz[i] = 0.0;
      } else {
        A[i * NZ + i] += lambda;
        dz[i] = -g[i];
      }
    }
    if (cholesky_solve(A, dz)) { mu *= 10.0; continue; }
    double step = 0.0;
    for (int i = 0; i < NZ; ++i) {
      double v = z[i] + dz[i];
      zt[i] = v < lo[i] ? lo[i] : (v > hi[i] ? hi[i] : v);
      step += (zt[i] - z[i]) * (zt[i] - z[i]);
    }
    if (step < 1e-30) break; /* stuck on the bounds or at a stationary point */
    double ct = INFINITY;
    if (!evaluate(zt, p, c, o->w_rot, et, Jt, iw, w)) ct = cost_of(et);
    if (ct < cost) {
      /* Accepted steps that barely lower the cost mean a local minimum: give up this start. */
      stall = (cost - ct < 1e-3 * cost) ? stall + 1 : 0;
      if (stall >= 4) { it++; memcpy(z, zt, sizeof(zt)); memcpy(e, et, sizeof(et)); cost = ct; break; }
      memcpy(z, zt, sizeof(zt));
      memcpy(e, et, sizeof(et));
      memcpy(J, Jt, sizeof(Jt));
      cost = ct;
      mu = mu * 0.2 > 1e-8 ? mu * 0.2 : 1e-8;
    } else {
      mu *= 5.0;
      if (mu > 1e12) break;
    }
  }
  *iters += it;
  *cost_out = cost;
  errors_of(e, o->w_rot, &pe, &re);
  return pe <= o->tol_pos && re <= o->tol_rot;
}

int ik_solve(long n, const double *pp, long p_stride, const double *C, const double *qlo, const double *qhi,
             long q_stride, const double *slo, const double *shi, const double *Z0, uint64_t seed,
             const uint64_t *states, const ik_opts *o, int threads,
             double *Zout, int8_t *success, double *pos_err, double *rot_err,
             int32_t *iterations, int32_t *starts) {
#ifdef _OPENMP
  if (threads <= 0) threads = omp_get_max_threads();
  /* chunks of 16 rows, fewer for a small batch so that every thread gets some of it */
  long chunk = n / (4L * threads);
  chunk = chunk < 1 ? 1 : (chunk > 16 ? 16 : chunk);
#pragma omp parallel for schedule(dynamic, chunk) num_threads(threads)
#endif
  for (long k = 0; k < n; ++k) {
    casadi_int iw[SZ_IW > 0 ? SZ_IW : 1];
    double w[SZ_W > 0 ? SZ_W : 1];
    double lo[NZ], hi[NZ], z[NZ], zbest[NZ], e[NE], J[NE * NZ], ebest[NE];
    for (int i = 0; i < NQ; ++i) { lo[i] = qlo[k * q_stride + i]; hi[i] = qhi[k * q_stride + i]; }
    for (int i = 0; i < NF; ++i) { lo[NQ + i] = slo[k * NF + i]; hi[NQ + i] = shi[k * NF + i]; }
    const double *c = C + k * NC, *p = pp + k * p_stride;
    uint64_t state = states ? states[k] : seed ^ (0xD1B54A32D192ED03ULL * (uint64_t)(k + 1));
    int it = 0, s = 0, ok = 0;
    double best = INFINITY, cost;
    for (s = 0; s <= o->restarts && !ok; ++s) {
      if (s == 0) {
        memcpy(z, Z0 + k * NZ, sizeof(z));
      } else {
        for (int i = 0; i < NZ; ++i) z[i] = lo[i] + (hi[i] - lo[i]) * uniform01(&state);
      }
      ok = lm_run(z, lo, hi, p, c, o, e, J, &it, &cost, iw, w);
      if (ok || cost < best || s == 0) {
        best = cost;
        memcpy(zbest, z, sizeof(z));
        memcpy(ebest, e, sizeof(e));
      }
    }
    memcpy(Zout + k * NZ, zbest, sizeof(zbest));
    errors_of(ebest, o->w_rot, pos_err + k, rot_err + k);
    success[k] = (int8_t)ok;
    iterations[k] = it;
    starts[k] = s;
  }
  return 0;
}
"""
