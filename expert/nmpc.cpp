#include "expert/nmpc.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include <IpIpoptApplication.hpp>
#include <IpRegOptions.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

namespace swarmsim::expert {

using Ipopt::Index;
using Ipopt::Number;

namespace {

constexpr double kInf = 1e19;  // Ipopt's default nlp_upper_bound_inf

// Variable offsets of the stage layout described in nmpc.hpp.
inline int iu(int l) { return 9 * l; }            // u_l, l = 0 .. P-1
inline int ip(int l) { return 9 * (l - 1) + 3; }  // p_l, l = 1 .. P
inline int iv(int l) { return 9 * (l - 1) + 6; }  // v_l, l = 1 .. P

inline Vec3 get3(const Number* x, int i) { return {x[i], x[i + 1], x[i + 2]}; }

// Squared distance from p to an axis-aligned box and the offset vector realising it.
inline double box_offset(const ObstacleShape& o, const Vec3& p, Vec3& off) {
  for (int k = 0; k < 3; ++k)
    off[k] = p[k] < o.a[k] ? p[k] - o.a[k] : (p[k] > o.b[k] ? p[k] - o.b[k] : 0.0);
  return off.squaredNorm();
}

// One safety constraint row g(p_step) >= lower.
struct SafetyRow {
  enum Kind { kAgent, kCylinder, kBox } kind;
  int step;      // l = 1 .. P
  int index;     // neighbour or obstacle index in the Problem
  double lower;  // m^2
};

class NmpcTnlp : public Ipopt::TNLP {
 public:
  // scaled: the slack variables are t_k = penalty_k s_k (see is()); else s_k itself.
  NmpcTnlp(const ExpertConfig& cfg, const Problem& pr, bool scaled, Solution& out)
      : cfg_(cfg), pr_(pr), out_(out), P_(cfg.horizon), scaled_(scaled) {
    build_bounds();  // build_rows() prunes with the velocity bounds
    build_rows();
    const auto seen = std::count_if(pr.neighbours.begin(), pr.neighbours.end(),
                                    [](const NeighbourState& s) { return s.seen; });
    for (const NeighbourState& s : pr.neighbours)
      w_sep_.push_back(s.seen ? cfg.w_sep / static_cast<double>(seen) : 0.0);
    n_ = 9 * P_ + static_cast<int>(rows_.size());
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_;
    m = 6 * P_ + static_cast<Index>(rows_.size());
    nnz_jac = 21 * P_ - 9 + 4 * static_cast<Index>(rows_.size());
    nnz_h = 24 * P_;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl,
                       Number* gu) override {
    for (int l = 0; l < P_; ++l) {
      for (int c = 0; c < 3; ++c) {
        xl[iu(l) + c] = -cfg_.u_max;
        xu[iu(l) + c] = cfg_.u_max;
        xl[ip(l + 1) + c] = -kInf;
        xu[ip(l + 1) + c] = kInf;
        xl[iv(l + 1) + c] = v_lo_[l][c];
        xu[iv(l + 1) + c] = v_hi_[l][c];
      }
      xl[ip(l + 1) + 2] = z_lo_[l];
    }
    for (int r = 0; r < 6 * P_; ++r) gl[r] = gu[r] = 0.0;
    for (std::size_t k = 0; k < rows_.size(); ++k) {
      gl[6 * P_ + k] = rows_[k].lower;
      gu[6 * P_ + k] = kInf;
      xl[is(k)] = 0.0;
      xu[is(k)] = kInf;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_l,
                          Number* z_u, Index m, bool init_lambda, Number* lambda) override {
    if (init_z || init_lambda) {
      if (!warm_starts_duals(cfg_, pr_)) return false;
      const Duals& d = pr_.warm_duals;
      std::copy(d.z_l.begin(), d.z_l.end(), z_l);
      std::copy(d.z_u.begin(), d.z_u.end(), z_u);
      std::copy(d.lambda.begin(), d.lambda.end(), lambda);
      // Safety rows start inactive: lambda 0 and, for the scaled slack t_k, z = 1 - lambda = 1.
      std::fill(z_l + 9 * P_, z_l + n, 1.0);
      std::fill(z_u + 9 * P_, z_u + n, 0.0);
      std::fill(lambda + 6 * P_, lambda + m, 0.0);
    }
    std::vector<double> u(3 * P_, 0.0);
    if (pr_.warm_u.size() == u.size())
      for (int k = 0; k < 3 * P_; ++k) u[k] = std::clamp(pr_.warm_u[k], -cfg_.u_max, cfg_.u_max);
    const std::vector<double> x0 = rollout(cfg_, pr_.p0, pr_.v0, u);
    std::copy(x0.begin(), x0.end(), x);
    // Slacks start at zero: Ipopt's filter treats a violated row as infeasibility to remove
    // (fast), where a start made feasible by large slacks would crawl down the penalty.
    std::fill(x + 9 * P_, x + n, 0.0);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    double sum = 0;
    for (std::size_t k = 0; k < rows_.size(); ++k) sum += cost(rows_[k]) * x[is(k)];
    for (int l = 0; l < P_; ++l) sum += cfg_.w_u * get3(x, iu(l)).squaredNorm();
    for (int l = 1; l <= P_; ++l) {
      const Vec3 p = get3(x, ip(l)), v = get3(x, iv(l));
      sum += cfg_.w_mig * (v - cfg_.v_ref * goal_dir(p)).squaredNorm();
      sum += cfg_.w_alt * (p.z() - pr_.goal.z()) * (p.z() - pr_.goal.z());
      for (std::size_t j = 0; j < pr_.neighbours.size(); ++j) {
        const double a = (p - predicted(j, l)).squaredNorm() - cfg_.d_ref * cfg_.d_ref;
        sum += w_sep_[j] * a * a;
      }
    }
    f = sum;
    return true;
  }

  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    for (int l = 0; l < P_; ++l)
      for (int c = 0; c < 3; ++c) grad[iu(l) + c] = 2.0 * cfg_.w_u * x[iu(l) + c];
    for (int l = 1; l <= P_; ++l) {
      const Vec3 p = get3(x, ip(l)), v = get3(x, iv(l));
      const Mig g = migration(p, v);
      Vec3 gp = g.grad_p;
      gp.z() += 2.0 * cfg_.w_alt * (p.z() - pr_.goal.z());
      for (std::size_t j = 0; j < pr_.neighbours.size(); ++j) {
        const Vec3 d = p - predicted(j, l);
        const double a = d.squaredNorm() - cfg_.d_ref * cfg_.d_ref;
        gp += 4.0 * w_sep_[j] * a * d;
      }
      for (int c = 0; c < 3; ++c) {
        grad[ip(l) + c] = gp[c];
        grad[iv(l) + c] = g.grad_v[c];
      }
    }
    for (std::size_t k = 0; k < rows_.size(); ++k) grad[is(k)] = cost(rows_[k]);
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    const double dt = cfg_.dt, h = 0.5 * dt * dt;
    for (int l = 0; l < P_; ++l) {
      const Vec3 p = l == 0 ? pr_.p0 : get3(x, ip(l));
      const Vec3 v = l == 0 ? pr_.v0 : get3(x, iv(l));
      const Vec3 u = get3(x, iu(l));
      const Vec3 rp = get3(x, ip(l + 1)) - p - dt * v - h * u;
      const Vec3 rv = get3(x, iv(l + 1)) - v - dt * u;
      for (int c = 0; c < 3; ++c) {
        g[6 * l + c] = rp[c];
        g[6 * l + 3 + c] = rv[c];
      }
    }
    for (std::size_t k = 0; k < rows_.size(); ++k) {
      Vec3 grad;
      g[6 * P_ + k] = safety(rows_[k], get3(x, ip(rows_[k].step)), grad) + x[is(k)] / scale(rows_[k]);
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* irow, Index* jcol,
                  Number* val) override {
    const double dt = cfg_.dt, h = 0.5 * dt * dt;
    int e = 0;
    auto put = [&](int r, int c, double v) {
      if (val) val[e] = v;
      else irow[e] = r, jcol[e] = c;
      ++e;
    };
    for (int l = 0; l < P_; ++l) {
      for (int c = 0; c < 3; ++c) {
        const int rp = 6 * l + c, rv = 6 * l + 3 + c;
        put(rp, ip(l + 1) + c, 1.0);
        put(rp, iu(l) + c, -h);
        if (l > 0) put(rp, ip(l) + c, -1.0), put(rp, iv(l) + c, -dt);
        put(rv, iv(l + 1) + c, 1.0);
        put(rv, iu(l) + c, -dt);
        if (l > 0) put(rv, iv(l) + c, -1.0);
      }
    }
    for (std::size_t k = 0; k < rows_.size(); ++k) {
      const int l = rows_[k].step;
      Vec3 grad = Vec3::Zero();
      if (val) safety(rows_[k], get3(x, ip(l)), grad);
      for (int c = 0; c < 3; ++c) put(6 * P_ + static_cast<int>(k), ip(l) + c, grad[c]);
      put(6 * P_ + static_cast<int>(k), is(k), 1.0 / scale(rows_[k]));
    }
    return true;
  }

  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda,
              bool, Index, Index* irow, Index* jcol, Number* val) override {
    if (!val) {
      int e = 0;
      for (int l = 0; l < P_; ++l) {
        for (int c = 0; c < 3; ++c) irow[e] = jcol[e] = iu(l) + c, ++e;
        const int base = ip(l + 1);
        for (int a = 0; a < 6; ++a)
          for (int b = 0; b <= a; ++b) irow[e] = base + a, jcol[e] = base + b, ++e;
      }
      return true;
    }
    // Per-stage 6x6 Hessian blocks over (p_l, v_l), constraint terms added row by row.
    std::vector<Eigen::Matrix<double, 6, 6>> blocks(P_ + 1, Eigen::Matrix<double, 6, 6>::Zero());
    for (int l = 1; l <= P_; ++l) {
      const Vec3 p = get3(x, ip(l)), v = get3(x, iv(l));
      const Mig g = migration(p, v);
      Eigen::Matrix<double, 6, 6>& H = blocks[l];
      H.topLeftCorner<3, 3>() = g.h_pp;
      H.bottomLeftCorner<3, 3>() = g.h_vp;
      H.topRightCorner<3, 3>() = g.h_vp.transpose();
      H.bottomRightCorner<3, 3>() = 2.0 * cfg_.w_mig * engine::Mat3::Identity();
      H(2, 2) += 2.0 * cfg_.w_alt;
      for (std::size_t j = 0; j < pr_.neighbours.size(); ++j) {
        const Vec3 d = p - predicted(j, l);
        const double a = d.squaredNorm() - cfg_.d_ref * cfg_.d_ref;
        H.topLeftCorner<3, 3>() +=
            4.0 * w_sep_[j] * (a * engine::Mat3::Identity() + 2.0 * d * d.transpose());
      }
      H *= obj_factor;
    }
    for (std::size_t k = 0; k < rows_.size(); ++k) {
      const SafetyRow& r = rows_[k];
      const double lam = lambda[6 * P_ + k];
      Eigen::Matrix<double, 6, 6>& H = blocks[r.step];
      if (r.kind == SafetyRow::kAgent) {
        for (int c = 0; c < 3; ++c) H(c, c) += 2.0 * lam;
      } else if (r.kind == SafetyRow::kCylinder) {
        H(0, 0) += 2.0 * lam;
        H(1, 1) += 2.0 * lam;
      } else {
        Vec3 off;
        box_offset(pr_.obstacles[r.index], get3(x, ip(r.step)), off);
        for (int c = 0; c < 3; ++c)
          if (off[c] != 0.0) H(c, c) += 2.0 * lam;
      }
    }
    int e = 0;
    for (int l = 0; l < P_; ++l) {
      for (int c = 0; c < 3; ++c) val[e++] = obj_factor * 2.0 * cfg_.w_u;
      const Eigen::Matrix<double, 6, 6>& H = blocks[l + 1];
      for (int a = 0; a < 6; ++a)
        for (int b = 0; b <= a; ++b) val[e++] = H(a, b);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_l,
                         const Number* z_u, Index, const Number*, const Number* lambda,
                         Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    out_.x.assign(x, x + 9 * P_);
    out_.duals.z_l.assign(z_l, z_l + 9 * P_);
    out_.duals.z_u.assign(z_u, z_u + 9 * P_);
    out_.duals.lambda.assign(lambda, lambda + 6 * P_);
    out_.objective = obj;
    out_.max_slack = 0.0;
    for (std::size_t k = 0; k < rows_.size(); ++k)
      out_.max_slack = std::max(out_.max_slack, x[is(k)] / scale(rows_[k]));
  }

 private:
  struct Mig {
    Vec3 grad_p, grad_v;
    engine::Mat3 h_pp, h_vp;  // h_vp: d^2 c / (dv dp)
  };

  // The slack of row k. Scaled as t_k = penalty * s_k, its cost is t_k and its bound multiplier
  // ~1 at the optimum, Ipopt's initial value: typical solves take 5.5 iterations. Unscaled, the
  // 1e5 cost gradient makes Ipopt scale the whole objective down (nlp_scaling_max_gradient):
  // 15 iterations, but feasibility first, which converges where the scaled form stalls.
  int is(std::size_t k) const { return 9 * P_ + static_cast<int>(k); }
  double penalty(const SafetyRow& r) const {
    return r.kind == SafetyRow::kAgent ? cfg_.agent_penalty : cfg_.obstacle_penalty;
  }
  double scale(const SafetyRow& r) const { return scaled_ ? penalty(r) : 1.0; }  // t_k / s_k
  double cost(const SafetyRow& r) const { return scaled_ ? 1.0 : penalty(r); }    // per t_k

  Vec3 predicted(std::size_t j, int l) const {
    return pr_.neighbours[j].p + (l * cfg_.dt) * pr_.neighbours[j].v;
  }

  // v*(p) / v_ref of eq. (6), smoothed near the goal: r / sqrt(|r|^2 + s^2).
  Vec3 goal_dir(const Vec3& p) const {
    const Vec3 r = pr_.goal - p;
    return r / std::sqrt(r.squaredNorm() + cfg_.goal_smoothing * cfg_.goal_smoothing);
  }

  // Derivatives of c = w |v - v_ref e(p)|^2, e = r / n, r = goal - p, n = sqrt(|r|^2 + s^2).
  Mig migration(const Vec3& p, const Vec3& v) const {
    const double w = cfg_.w_mig, vr = cfg_.v_ref, s2 = cfg_.goal_smoothing * cfg_.goal_smoothing;
    const Vec3 r = pr_.goal - p;
    const double n2 = r.squaredNorm() + s2, n = std::sqrt(n2);
    const Vec3 e = r / n;
    const double s = v.dot(e);
    const engine::Mat3 I = engine::Mat3::Identity(), ee = e * e.transpose();
    Mig m;
    m.grad_v = 2.0 * w * (v - vr * e);
    m.grad_p = 2.0 * w * vr * ((v - s * e) - vr * (s2 / n2) * e) / n;
    m.h_vp = 2.0 * w * vr * (I - ee) / n;
    m.h_pp = 2.0 * w * vr * (v * e.transpose() + e * v.transpose() + s * I - 3.0 * s * ee) / n2 +
             2.0 * w * vr * vr * s2 * (I - 4.0 * ee) / (n2 * n2);
    return m;
  }

  // Value and gradient (w.r.t. p_l) of a safety row.
  double safety(const SafetyRow& r, const Vec3& p, Vec3& grad) const {
    if (r.kind == SafetyRow::kAgent) {
      const Vec3 d = p - predicted(r.index, r.step);
      grad = 2.0 * d;
      return d.squaredNorm();
    }
    const ObstacleShape& o = pr_.obstacles[r.index];
    if (r.kind == SafetyRow::kCylinder) {
      const double dx = p.x() - o.a.x(), dy = p.y() - o.a.y();
      grad = {2.0 * dx, 2.0 * dy, 0.0};
      return dx * dx + dy * dy;
    }
    Vec3 off;
    const double d2 = box_offset(o, p, off);
    grad = 2.0 * off;
    return d2;
  }

  // Keeps the rows that some admissible control could make active: the box of positions
  // reachable at step l is within the safety distance plus a margin. Per axis, the fastest
  // (slowest) velocity sequence the bounds allow -- full acceleration until v_hi_ (v_lo_) --
  // maximises (minimises) every p_l at once, p_{l+1} = p_l + dt (v_l + v_{l+1}) / 2.
  void build_rows() {
    const double dt = cfg_.dt, dv = dt * cfg_.u_max;
    Vec3 p_lo = pr_.p0, p_hi = pr_.p0, v_lo = pr_.v0, v_hi = pr_.v0;
    for (int l = 1; l <= P_; ++l) {
      for (int c = 0; c < 3; ++c) {
        const double lo = std::max(v_lo_[l - 1][c], v_lo[c] - dv);
        const double hi = std::min(v_hi_[l - 1][c], v_hi[c] + dv);
        p_lo[c] += 0.5 * dt * (v_lo[c] + lo);
        p_hi[c] += 0.5 * dt * (v_hi[c] + hi);
        v_lo[c] = lo;
        v_hi[c] = hi;
      }
      if ((l - 1) % cfg_.safety_stride != 0) continue;  // the reachable box above still advances
      // Offset from the reachable box to a point (per axis, zero inside).
      auto gap = [&](const Vec3& q) -> Vec3 {
        return (p_lo - q).cwiseMax(q - p_hi).cwiseMax(0.0);
      };
      for (std::size_t j = 0; j < pr_.neighbours.size(); ++j)
        if (gap(predicted(j, l)).norm() <= cfg_.d_agent_safety + cfg_.prune_margin)
          rows_.push_back({SafetyRow::kAgent, l, static_cast<int>(j),
                           cfg_.d_agent_safety * cfg_.d_agent_safety});
      for (std::size_t k = 0; k < pr_.obstacles.size(); ++k) {
        const ObstacleShape& o = pr_.obstacles[k];
        if (o.kind == ObstacleShape::kCylinder) {
          const double d = gap(o.a).head<2>().norm() - o.a.z();
          const double clear = o.a.z() + cfg_.d_obs_safety;
          if (d <= cfg_.d_obs_safety + cfg_.prune_margin)
            rows_.push_back({SafetyRow::kCylinder, l, static_cast<int>(k), clear * clear});
        } else {
          const Vec3 g = (o.a - p_hi).cwiseMax(p_lo - o.b).cwiseMax(0.0);  // box to box
          if (g.norm() <= cfg_.d_obs_safety + cfg_.prune_margin)
            rows_.push_back({SafetyRow::kBox, l, static_cast<int>(k),
                             cfg_.d_obs_safety * cfg_.d_obs_safety});
        }
      }
    }
  }

  // Bounds on v_l and z_l that the measured state can always meet: a state outside
  // [-v_max, v_max] or below z_min (the real drone tracks the plan imperfectly) is brought back
  // at half the maximum acceleration instead of making the problem infeasible.
  void build_bounds() {
    const double dt = cfg_.dt, a = 0.5 * cfg_.u_max;
    v_lo_.resize(P_);
    v_hi_.resize(P_);
    z_lo_.resize(P_);
    for (int l = 0; l < P_; ++l)
      for (int c = 0; c < 3; ++c) {
        const double vb = c == 2 ? cfg_.vz_max : cfg_.v_max, back = a * (l + 1) * dt;
        v_hi_[l][c] = std::max(vb, pr_.v0[c] - back);
        v_lo_[l][c] = std::min(-vb, pr_.v0[c] + back);
      }
    double z = pr_.p0.z(), vz = pr_.v0.z();  // a climb at half acceleration toward vz_max / 2
    for (int l = 0; l < P_; ++l) {
      const double u = std::clamp((0.5 * cfg_.vz_max - vz) / dt, -a, a);
      z += dt * vz + 0.5 * dt * dt * u;
      vz += dt * u;
      z_lo_[l] = std::min(cfg_.z_min, z);
    }
  }

  const ExpertConfig& cfg_;
  const Problem& pr_;
  Solution& out_;
  const int P_;
  const bool scaled_;
  int n_ = 0;
  std::vector<SafetyRow> rows_;
  std::vector<double> w_sep_;      // (neighbours) 1/m^4, w_sep / |N_i| for those in N_i, else 0
  std::vector<Vec3> v_lo_, v_hi_;  // (P) m/s, bounds of v_1 .. v_P
  std::vector<double> z_lo_;       // (P) m, lower bound of p_1.z .. p_P.z
};

}  // namespace

bool Solution::ok() const {
  if (status != Ipopt::Solve_Succeeded && status != Ipopt::Solved_To_Acceptable_Level) return false;
  if (x.empty()) return false;
  return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}
Vec3 Solution::u(int l) const { return get3(x.data(), iu(l)); }
Vec3 Solution::p(int l) const { return get3(x.data(), ip(l)); }
Vec3 Solution::v(int l) const { return get3(x.data(), iv(l)); }

bool warm_starts_duals(const ExpertConfig& cfg, const Problem& p) {
  const std::size_t P = cfg.horizon;
  return cfg.ipopt.warm_start_duals && p.warm_duals.z_l.size() == 9 * P &&
         p.warm_duals.z_u.size() == 9 * P && p.warm_duals.lambda.size() == 6 * P;
}

std::vector<double> rollout(const ExpertConfig& cfg, const Vec3& p0, const Vec3& v0,
                            const std::vector<double>& u) {
  const int P = cfg.horizon;
  const double dt = cfg.dt, h = 0.5 * dt * dt;
  std::vector<double> x(9 * P);
  Vec3 p = p0, v = v0;
  for (int l = 0; l < P; ++l) {
    const Vec3 a = get3(u.data(), 3 * l);
    p = p + dt * v + h * a;
    v = v + dt * a;
    for (int c = 0; c < 3; ++c) {
      x[iu(l) + c] = a[c];
      x[ip(l + 1) + c] = p[c];
      x[iv(l + 1) + c] = v[c];
    }
  }
  return x;
}

struct NmpcSolver::App {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> ipopt;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> retry;  // mu_strategy adaptive; null unless ipopt.retry
};

namespace {

Ipopt::SmartPtr<Ipopt::IpoptApplication> make_ipopt(
    const IpoptConfig& c, MuStrategy mu_strategy,
    const std::vector<std::pair<std::string, std::string>>& extra_options) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *app->Options();
  o.SetStringValue("sb", "yes");  // no banner
  o.SetIntegerValue("print_level", c.print_level);
  o.SetStringValue("linear_solver", "mumps");
  o.SetIntegerValue("mumps_pivot_order", c.mumps_pivot_order);
  o.SetIntegerValue("mumps_mem_percent", c.mumps_mem_percent);
  o.SetStringValue("hessian_approximation", "exact");
  o.SetNumericValue("tol", c.tol);
  o.SetNumericValue("acceptable_tol", c.acceptable_tol);
  o.SetIntegerValue("acceptable_iter", c.acceptable_iter);
  o.SetNumericValue("constr_viol_tol", c.constr_viol_tol);
  o.SetNumericValue("compl_inf_tol", c.compl_inf_tol);
  o.SetIntegerValue("max_iter", c.max_iter);
  o.SetNumericValue("max_cpu_time", c.max_cpu_time);
  o.SetNumericValue("mu_init", c.mu_init);
  o.SetNumericValue("bound_push", c.bound_push);
  o.SetNumericValue("bound_frac", c.bound_frac);
  for (const char* k : {"warm_start_bound_push", "warm_start_slack_bound_push"})
    o.SetNumericValue(k, c.bound_push);
  for (const char* k : {"warm_start_bound_frac", "warm_start_slack_bound_frac"})
    o.SetNumericValue(k, c.bound_frac);
  o.SetNumericValue("warm_start_mult_bound_push", c.warm_start_mult_bound_push);
  o.SetStringValue("mu_strategy", engine::name_of(mu_strategy));
  o.SetStringValue("least_square_init_duals", "no");
  o.SetIntegerValue("min_refinement_steps", c.min_refinement_steps);
  for (const auto& [k, v] : extra_options) {
    // Each extra option goes through the setter of its registered type.
    Ipopt::SmartPtr<const Ipopt::RegisteredOption> opt = app->RegOptions()->GetOption(k);
    const bool set = !Ipopt::IsValid(opt)                      ? false
                     : opt->Type() == Ipopt::OT_Number  ? o.SetNumericValue(k, std::stod(v))
                     : opt->Type() == Ipopt::OT_Integer ? o.SetIntegerValue(k, std::stoi(v))
                                                        : o.SetStringValue(k, v);
    if (!set) throw engine::ConfigError("expert.ipopt: bad Ipopt option " + k + "=" + v);
  }
  std::istringstream no_options_file;  // never read ./ipopt.opt: a solve depends on the config only
  if (app->Initialize(no_options_file) != Ipopt::Solve_Succeeded)
    throw engine::ConfigError("expert.ipopt: Ipopt rejected the options");
  return app;
}

// `warm`: start from problem.warm_duals (Ipopt reads its options afresh on every solve).
Solution solve_with(Ipopt::IpoptApplication& app, const ExpertConfig& cfg, const Problem& problem,
                    bool scaled_slacks, bool warm) {
  Solution out;
  app.Options()->SetStringValue("warm_start_init_point", warm ? "yes" : "no");
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new NmpcTnlp(cfg, problem, scaled_slacks, out);
  out.status = app.OptimizeTNLP(nlp);
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> st = app.Statistics(); Ipopt::IsValid(st))
    out.iterations = st->IterationCount();
  return out;
}

}  // namespace

NmpcSolver::NmpcSolver(const ExpertConfig& cfg,
                       std::vector<std::pair<std::string, std::string>> extra_options)
    : cfg_(cfg), app_(std::make_unique<App>()) {
  app_->ipopt = make_ipopt(cfg.ipopt, cfg.ipopt.mu_strategy, extra_options);
  if (cfg.ipopt.retry) app_->retry = make_ipopt(cfg.ipopt, MuStrategy::kAdaptive, extra_options);
}

NmpcSolver::~NmpcSolver() = default;

Solution NmpcSolver::solve(const Problem& problem) {
  Solution out = solve_with(*app_->ipopt, cfg_, problem, true, warm_starts_duals(cfg_, problem));
  if (out.ok() || !Ipopt::IsValid(app_->retry)) return out;
  const int first = out.iterations;
  out = solve_with(*app_->retry, cfg_, problem, false, false);  // a cold start where the warm one stalled
  out.iterations += first;
  return out;
}

// --- binary form: little helpers over a byte vector --------------------------------------

namespace {

template <class T>
void put(std::vector<char>& out, const T& v) {
  const std::size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &v, sizeof(T));
}
void put_vec3(std::vector<char>& out, const Vec3& v) {
  for (int c = 0; c < 3; ++c) put(out, v[c]);
}
void put_doubles(std::vector<char>& out, const std::vector<double>& v) {
  put(out, static_cast<std::uint32_t>(v.size()));
  for (double x : v) put(out, x);
}
void put_duals(std::vector<char>& out, const Duals& d) {
  put_doubles(out, d.z_l), put_doubles(out, d.z_u), put_doubles(out, d.lambda);
}

struct Cursor {
  const char* p;
  const char* end;
  template <class T>
  bool get(T& v) {
    if (static_cast<std::size_t>(end - p) < sizeof(T)) return false;
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T);
    return true;
  }
  bool get_vec3(Vec3& v) { return get(v[0]) && get(v[1]) && get(v[2]); }
  bool get_count(std::uint32_t& n, std::size_t item) {
    return get(n) && static_cast<std::size_t>(end - p) / item >= n;
  }
  bool get_doubles(std::vector<double>& v) {
    std::uint32_t n = 0;
    if (!get_count(n, sizeof(double))) return false;
    v.resize(n);
    for (double& x : v)
      if (!get(x)) return false;
    return true;
  }
  bool get_duals(Duals& d) { return get_doubles(d.z_l) && get_doubles(d.z_u) && get_doubles(d.lambda); }
};

}  // namespace

void serialize(const Problem& p, std::vector<char>& out) {
  out.clear();
  put_vec3(out, p.p0);
  put_vec3(out, p.v0);
  put_vec3(out, p.goal);
  put(out, static_cast<std::uint32_t>(p.neighbours.size()));
  for (const NeighbourState& n : p.neighbours)
    put_vec3(out, n.p), put_vec3(out, n.v), put(out, static_cast<std::uint8_t>(n.seen));
  put(out, static_cast<std::uint32_t>(p.obstacles.size()));
  for (const ObstacleShape& o : p.obstacles)
    put(out, static_cast<std::int32_t>(o.kind)), put_vec3(out, o.a), put_vec3(out, o.b);
  put_doubles(out, p.warm_u);
  put_duals(out, p.warm_duals);
}

bool deserialize(const char* data, std::size_t size, Problem& p) {
  Cursor c{data, data + size};
  std::uint32_t n = 0;
  if (!c.get_vec3(p.p0) || !c.get_vec3(p.v0) || !c.get_vec3(p.goal)) return false;
  if (!c.get_count(n, 6 * sizeof(double) + 1)) return false;
  p.neighbours.resize(n);
  for (NeighbourState& s : p.neighbours) {
    std::uint8_t seen = 0;
    if (!c.get_vec3(s.p) || !c.get_vec3(s.v) || !c.get(seen) || seen > 1) return false;
    s.seen = seen != 0;
  }
  if (!c.get_count(n, 4 + 6 * sizeof(double))) return false;
  p.obstacles.resize(n);
  for (ObstacleShape& o : p.obstacles) {
    std::int32_t kind = 0;
    if (!c.get(kind) || !c.get_vec3(o.a) || !c.get_vec3(o.b)) return false;
    if (kind != ObstacleShape::kCylinder && kind != ObstacleShape::kBox) return false;
    o.kind = static_cast<ObstacleShape::Kind>(kind);
  }
  if (!c.get_doubles(p.warm_u) || !c.get_duals(p.warm_duals)) return false;
  return c.p == c.end;
}

void serialize(const Solution& s, std::vector<char>& out) {
  out.clear();
  put(out, static_cast<std::int32_t>(s.status));
  put(out, static_cast<std::int32_t>(s.iterations));
  put(out, s.objective);
  put(out, s.max_slack);
  put_doubles(out, s.x);
  put_duals(out, s.duals);
}

bool deserialize(const char* data, std::size_t size, Solution& s) {
  Cursor c{data, data + size};
  std::int32_t status = 0, iterations = 0;
  if (!c.get(status) || !c.get(iterations) || !c.get(s.objective) || !c.get(s.max_slack))
    return false;
  if (!c.get_doubles(s.x) || !c.get_duals(s.duals)) return false;
  s.status = status;
  s.iterations = iterations;
  return c.p == c.end;
}

}  // namespace swarmsim::expert
