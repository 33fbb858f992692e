// Native OMPL planning (companion of ompl_native.py): the planners of vine_prune's comparison
// (Molaei & Ghatrehsamani 2022, Section 10-11) and every study's planned motions. Built once per
// machine by pipeline/toolkit/ompl_native.py with g++ against Debian's libompl-dev and loaded with
// ctypes; the state validity check is a C function pointer (the CasADi-generated capsule
// clearance of pipeline/toolkit/collision.py, one shared library per scene), so no Python runs
// while a planner searches.
//
// C API (every array row-major float64):
//   vp_plan(...)       one query with one planner; returns 0, or a negative error code
//   vp_clearance(...)  the clearance function at N postures, through the same pointer
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/config.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace ob = ompl::base;
namespace og = ompl::geometric;

// CasADi's generated signature (casadi_int = long long int by default)
typedef int (*casadi_fn)(const double **arg, double **res, long long *iw, double *w, int mem);

namespace {

struct Clearance {
    casadi_fn fn;
    mutable std::vector<const double *> arg;
    mutable std::vector<double *> res;
    mutable std::vector<long long> iw;
    mutable std::vector<double> w;
    mutable double env = 0.0, own = 0.0;

    Clearance(casadi_fn f, int sz_arg, int sz_res, int sz_iw, int sz_w)
        : fn(f), arg(sz_arg > 1 ? sz_arg : 1), res(sz_res > 2 ? sz_res : 2), iw(sz_iw > 1 ? sz_iw : 1),
          w(sz_w > 1 ? sz_w : 1) {}

    // smallest clearances [m] to the environment and between non-adjacent links
    void operator()(const double *q) const {
        arg[0] = q;
        res[0] = &env;
        res[1] = &own;
        fn(arg.data(), res.data(), iw.data(), w.data(), 0);
    }
};

class Checker : public ob::StateValidityChecker {
  public:
    Checker(const ob::SpaceInformationPtr &si, const Clearance &c, bool self, long long *count)
        : ob::StateValidityChecker(si), c_(c), self_(self), count_(count) {}

    bool isValid(const ob::State *s) const override {
        ++*count_;
        c_(s->as<ob::RealVectorStateSpace::StateType>()->values);
        return c_.env >= 0.0 && (!self_ || c_.own >= 0.0);
    }

  private:
    const Clearance &c_;
    bool self_;
    long long *count_;
};

// Counts the states a planner draws (uniform, near, Gaussian): the second machine-independent
// budget. Lazy planners (LazyRRT) grow their graph without checking it, so a check budget
// alone does not stop them.
class CountingSampler : public ob::StateSampler {
  public:
    CountingSampler(const ob::StateSpace *space, ob::StateSamplerPtr inner, long long *count)
        : ob::StateSampler(space), inner_(std::move(inner)), count_(count) {}
    void sampleUniform(ob::State *s) override {
        ++*count_;
        inner_->sampleUniform(s);
    }
    void sampleUniformNear(ob::State *s, const ob::State *near, double d) override {
        ++*count_;
        inner_->sampleUniformNear(s, near, d);
    }
    void sampleGaussian(ob::State *s, const ob::State *mean, double sd) override {
        ++*count_;
        inner_->sampleGaussian(s, mean, sd);
    }

  private:
    ob::StateSamplerPtr inner_;
    long long *count_;
};

ob::PlannerPtr make_planner(int id, const ob::SpaceInformationPtr &si) {
    switch (id) {  // order of PLANNERS in ompl_native.py
        case 0: return std::make_shared<og::RRT>(si);
        case 1: return std::make_shared<og::LazyRRT>(si);
        case 2: return std::make_shared<og::RRTConnect>(si);
        case 3: return std::make_shared<og::KPIECE1>(si);
        case 4: return std::make_shared<og::BKPIECE1>(si);
        case 5: return std::make_shared<og::LBKPIECE1>(si);
        case 6: return std::make_shared<og::EST>(si);
        case 7: return std::make_shared<og::SBL>(si);
        default: return nullptr;
    }
}

}  // namespace

extern "C" {

// Debian's config.h leaves OMPL_VERSION empty; the numeric parts are set
#define VP_STR2(x) #x
#define VP_STR(x) VP_STR2(x)
const char *vp_ompl_version() {
    return VP_STR(OMPL_MAJOR_VERSION) "." VP_STR(OMPL_MINOR_VERSION) "." VP_STR(OMPL_PATCH_VERSION);
}

// status: 0 exact solution, 1 check budget spent, 2 time cap hit, 3 other (no solution),
// 4 sample budget spent, 5 start or goal in collision (no search: OMPL's bidirectional
// planners would otherwise wait for a valid goal sample until the time cap)
int vp_plan(int planner, int n, const double *lo, const double *hi, const double *start, const double *goal,
            double resolution_rad, long long max_checks, long long max_samples, double time_limit_s,
            unsigned int seed, void *fn, int sz_arg, int sz_res, int sz_iw, int sz_w, int self_collision,
            int max_waypoints, double *path, int *n_waypoints, long long *checks, long long *samples,
            long long *vertices, double *time_s, int *status) {
    // A fresh seed before any OMPL object of this query exists: every RNG the space, the
    // samplers and the planner create takes its seed from this one (RNG::setSeed may be
    // called again later; OMPL logs an error about it, hence the silenced console).
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed == 0 ? 1u : seed);

    auto space = std::make_shared<ob::RealVectorStateSpace>(n);
    ob::RealVectorBounds b(n);
    for (int i = 0; i < n; ++i) {
        b.setLow(i, lo[i]);
        b.setHigh(i, hi[i]);
    }
    space->setBounds(b);
    long long drawn = 0;
    space->setStateSamplerAllocator([&drawn](const ob::StateSpace *sp) -> ob::StateSamplerPtr {
        return std::make_shared<CountingSampler>(sp, sp->allocDefaultStateSampler(), &drawn);
    });
    og::SimpleSetup ss(space);
    auto si = ss.getSpaceInformation();
    Clearance c(reinterpret_cast<casadi_fn>(fn), sz_arg, sz_res, sz_iw, sz_w);
    long long count = 0;
    ss.setStateValidityChecker(std::make_shared<Checker>(si, c, self_collision != 0, &count));
    si->setStateValidityCheckingResolution(resolution_rad / space->getMaximumExtent());
    ob::ScopedState<ob::RealVectorStateSpace> s0(space), s1(space);
    for (int i = 0; i < n; ++i) {
        s0[i] = start[i];
        s1[i] = goal[i];
    }
    ss.setStartAndGoalStates(s0, s1);
    auto p = make_planner(planner, si);
    if (!p) return -1;
    *n_waypoints = 0;
    *samples = 0;
    *vertices = 0;
    *time_s = 0.0;
    if (!si->isValid(s0.get()) || !si->isValid(s1.get())) {
        *checks = count;
        *status = 5;
        return 0;
    }
    ss.setPlanner(p);

    auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&t0] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    bool timed_out = false;
    ob::PlannerTerminationCondition ptc([&] {
        if (count >= max_checks || drawn >= max_samples) return true;
        if (elapsed() >= time_limit_s) timed_out = true;
        return timed_out;
    });
    ss.solve(ptc);
    *time_s = elapsed();
    *checks = count;
    *samples = drawn;
    ob::PlannerData pd(si);
    ss.getPlannerData(pd);
    *vertices = static_cast<long long>(pd.numVertices());
    *n_waypoints = 0;
    if (ss.haveExactSolutionPath()) {
        *status = 0;
        const og::PathGeometric &pg = ss.getSolutionPath();
        int m = static_cast<int>(pg.getStateCount());
        *n_waypoints = m;
        if (m > max_waypoints) return -2;  // caller retries with a larger buffer
        for (int k = 0; k < m; ++k) {
            const double *v = pg.getState(k)->as<ob::RealVectorStateSpace::StateType>()->values;
            for (int i = 0; i < n; ++i) path[k * n + i] = v[i];
        }
    } else {
        *status = timed_out ? 2 : (count >= max_checks ? 1 : (drawn >= max_samples ? 4 : 3));
    }
    return 0;
}

// clearances (environment, self) [m] of N postures Q (N, n), as the planners see them
void vp_clearance(void *fn, int sz_arg, int sz_res, int sz_iw, int sz_w, int n, int N, const double *Q,
                  double *env, double *own) {
    Clearance c(reinterpret_cast<casadi_fn>(fn), sz_arg, sz_res, sz_iw, sz_w);
    for (int k = 0; k < N; ++k) {
        c(Q + static_cast<long>(k) * n);
        env[k] = c.env;
        own[k] = c.own;
    }
}
}
