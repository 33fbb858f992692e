"""C source of the batched posture SQP driver (see :mod:`casadi_models.posture_sqp`).

Compiled together with two CasADi-generated functions of the arm's posture NLP:
``kkt(q, lam, fixed, delta, wf, mu, P) -> (dq, lam_new, f, c, gL, curv)`` (one regularised
KKT step) and ``fc(q, P) -> (f, c)``. The Python side puts ``#define`` lines for ``NQ``
(joints), ``NP`` (parameters per form: D, l, design vector), ``NCON`` (4) and the CasADi
work sizes ``SZ_ARG``, ``SZ_RES``, ``SZ_IW``, ``SZ_W`` (maxima over both functions) above
this text. Forms are independent (OpenMP over the batch); no random numbers are drawn here.
"""

C_SOURCE = r"""
#include <math.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

typedef struct {
  int max_iter;      /* SQP steps per start (phase 2) */
  int restore_iter;  /* LM steps putting a trial point back on c = 0 */
  double feas;       /* |c|_1 [m] below which a posture is on the manifold */
  double tol;        /* step [m or rad] below which the SQP stops */
  double done_cos;   /* |z . l| at or below which a form is at the global optimum */
} sqp_opts;

typedef struct { const double *lo, *hi, *P; casadi_int *iw; double *w; } ctx;

static double l1(const double *c) { double s = 0; for (int i = 0; i < NCON; ++i) s += fabs(c[i]); return s; }
static double sq(const double *c) { double s = 0; for (int i = 0; i < NCON; ++i) s += c[i] * c[i]; return s; }

static int all_finite(const double *x, int n) { for (int i = 0; i < n; ++i) if (!isfinite(x[i])) return 0; return 1; }

static int eval_fc(const ctx *k, const double *q, double *f, double *c) {
  const double *arg[SZ_ARG]; double *res[SZ_RES];
  memset(arg, 0, sizeof(arg)); memset(res, 0, sizeof(res));
  arg[0] = q; arg[1] = k->P; res[0] = f; res[1] = c;
  if (FC_NAME(arg, res, k->iw, k->w, 0)) return 1;
  return !(isfinite(*f) && all_finite(c, NCON));
}

static int eval_kkt(const ctx *k, const double *q, const double *lam, const double *fixed, double delta, double wf,
                    double mu, double *dq, double *lamn, double *f, double *c, double *gL, double *curv) {
  const double *arg[SZ_ARG]; double *res[SZ_RES];
  memset(arg, 0, sizeof(arg)); memset(res, 0, sizeof(res));
  arg[0] = q; arg[1] = lam; arg[2] = fixed; arg[3] = &delta; arg[4] = &wf; arg[5] = &mu; arg[6] = k->P;
  res[0] = dq; res[1] = lamn; res[2] = f; res[3] = c; res[4] = gL; res[5] = curv;
  if (KKT_NAME(arg, res, k->iw, k->w, 0)) return 1;
  return !(all_finite(dq, NQ) && isfinite(*curv));
}

static void clip_step(const ctx *k, const double *q, const double *dq, double t, double *out) {
  for (int i = 0; i < NQ; ++i) {
    double v = q[i] + t * dq[i];
    out[i] = v < k->lo[i] ? k->lo[i] : (v > k->hi[i] ? k->hi[i] : v);
  }
}

/* Projected Levenberg-Marquardt on |c|^2 from q (in place); 1 if it ends on the manifold. */
static int restore(const ctx *k, double *q, int max_iter, double feas, int *work) {
  double f, c[NCON], ct[NCON], dq[NQ], qt[NQ], lam[NCON] = {0}, lamn[NCON], gL[NQ], curv, fixed[NQ] = {0};
  if (eval_fc(k, q, &f, c)) return 0;
  if (l1(c) <= feas) return 1;
  double cc = sq(c), mu = 1e-4;
  for (int it = 0; it < max_iter; ++it) {
    ++*work;
    int bad = eval_kkt(k, q, lam, fixed, 1.0, 0.0, mu, dq, lamn, &f, ct, gL, &curv);
    if (bad) { mu *= 10; if (mu > 1e4) return 0; continue; }
    clip_step(k, q, dq, 1.0, qt);
    for (int i = 0; i < NQ; ++i)   /* a joint the step pushes through its bound is held there next time */
      fixed[i] = ((q[i] + dq[i] < k->lo[i] - 1e-12 && q[i] <= k->lo[i] + 1e-12) ||
                  (q[i] + dq[i] > k->hi[i] + 1e-12 && q[i] >= k->hi[i] - 1e-12)) ? 1.0 : 0.0;
    if (eval_fc(k, qt, &f, ct)) { mu *= 10; if (mu > 1e4) return 0; continue; }
    double cct = sq(ct);
    if (cct < cc) {
      memcpy(q, qt, sizeof(qt)); cc = cct; mu /= 3;
      if (l1(ct) <= feas) return 1;
    } else {
      mu *= 10;
      if (mu > 1e4) return 0;
    }
  }
  return 0;
}

/* Phase 2 from a posture on the manifold: active-set SQP, every trial point restored. */
static void optimise(const ctx *k, double *q, const sqp_opts *o, int *work) {
  double lam[NCON] = {0}, lamn[NCON], gL[NQ] = {0}, gnew[NQ], fixed[NQ], dq[NQ], qt[NQ], c[NCON], ct[NCON];
  double f, ft, curv, delta = 0.0;
  for (int it = 0; it < o->max_iter; ++it) {
    for (int i = 0; i < NQ; ++i) {
      int lo = q[i] <= k->lo[i] + 1e-12, hi = q[i] >= k->hi[i] - 1e-12;
      /* held while the Lagrangian gradient pushes it out (the bound multiplier's sign) */
      fixed[i] = (it == 0) ? (lo || hi) : ((lo && gL[i] >= 0) || (hi && gL[i] <= 0));
    }
    ++*work;
    int bad = eval_kkt(k, q, lam, fixed, delta, 1.0, 0.0, dq, lamn, &f, c, gnew, &curv) || curv < 0;
    for (int tries = 0; bad && tries < 14; ++tries) {     /* inertia-free curvature test */
      delta = fmin(fmax(10 * delta, 1e-6), 1e6);
      ++*work;
      bad = eval_kkt(k, q, lam, fixed, delta, 1.0, 0.0, dq, lamn, &f, c, gnew, &curv) || curv < 0;
    }
    if (bad) return;
    if (sqrt(f) <= o->done_cos) return;
    double t = 1.0;
    int accepted = 0;
    for (int bt = 0; bt < 10 && !accepted; ++bt, t *= 0.5) {   /* backtracking on f, staying on c = 0 */
      clip_step(k, q, dq, t, qt);
      if (!restore(k, qt, o->restore_iter, o->feas, work)) continue;
      if (eval_fc(k, qt, &ft, ct)) continue;
      accepted = l1(ct) <= o->feas && ft < f;
    }
    memcpy(lam, lamn, sizeof(lam)); memcpy(gL, gnew, sizeof(gL));
    delta /= 4;
    if (!accepted) return;
    double step = 0;
    for (int i = 0; i < NQ; ++i) step = fmax(step, fabs(qt[i] - q[i]));
    memcpy(q, qt, sizeof(qt));
    if (step <= o->tol) return;
  }
}

/* N forms, S starts each (q0: N x S x NQ, row-major), parameters P (N x NP). Per form the best start:
   on the manifold first, then the smallest f; starts after a globally optimal one are skipped.
   Outputs q (N x NQ), f (N; 2 where no start reached the manifold), starts used, SQP work (steps). */
int posture_sqp(long N, int S, const double *q0, const double *P, const double *lo, const double *hi,
                const sqp_opts *o, int threads, double *q, double *fout, int *used, int *work) {
  int err = 0;
#ifdef _OPENMP
  #pragma omp parallel for schedule(dynamic, 8) num_threads(threads > 0 ? threads : 1)
#endif
  for (long n = 0; n < N; ++n) {
    casadi_int iw[SZ_IW > 0 ? SZ_IW : 1];
    double w[SZ_W > 0 ? SZ_W : 1];
    ctx k = {lo, hi, P + n * NP, iw, w};
    double best = 2.0, qs[NQ], f, c[NCON];
    int wk = 0, s = 0;
    for (int i = 0; i < NQ; ++i) q[n * NQ + i] = NAN;
    for (; s < S && !(best <= 1.0 && sqrt(best) <= o->done_cos); ++s) {
      for (int i = 0; i < NQ; ++i) {
        double v = q0[(n * S + s) * NQ + i];
        qs[i] = isfinite(v) ? (v < lo[i] ? lo[i] : (v > hi[i] ? hi[i] : v)) : 0.5 * (lo[i] + hi[i]);
      }
      if (!restore(&k, qs, 2 * o->max_iter, o->feas, &wk)) continue;
      optimise(&k, qs, o, &wk);
      if (eval_fc(&k, qs, &f, c) || l1(c) > o->feas) continue;
      if (f < best - 1e-15) { best = f; memcpy(q + n * NQ, qs, sizeof(qs)); }
    }
    fout[n] = best; used[n] = s; work[n] = wk;
  }
  return err;
}
"""
