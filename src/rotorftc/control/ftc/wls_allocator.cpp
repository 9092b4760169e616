#include "rotorftc/control/ftc/wls_allocator.hpp"

#include <algorithm>
#include <cmath>

#include "rotorftc/control/detail/require.hpp"

namespace rotorftc::control::ftc {
namespace {

// Cholesky solve of the k x k leading block of H (symmetric positive definite), in place.
bool cholesky_solve(RotorMatrix& H, int k, double* x) {
  for (int j = 0; j < k; ++j) {
    double s = H(j, j);
    for (int m = 0; m < j; ++m) s -= H(j, m) * H(j, m);
    if (!(s > 0.0)) return false;
    const double ljj = std::sqrt(s);
    H(j, j) = ljj;
    for (int i = j + 1; i < k; ++i) {
      double t = H(i, j);
      for (int m = 0; m < j; ++m) t -= H(i, m) * H(j, m);
      H(i, j) = t / ljj;
    }
  }
  for (int i = 0; i < k; ++i) {  // L y = x
    double t = x[i];
    for (int m = 0; m < i; ++m) t -= H(i, m) * x[m];
    x[i] = t / H(i, i);
  }
  for (int i = k - 1; i >= 0; --i) {  // L^T z = y
    double t = x[i];
    for (int m = i + 1; m < k; ++m) t -= H(m, i) * x[m];
    x[i] = t / H(i, i);
  }
  return true;
}

}  // namespace

WlsAllocator::WlsAllocator(const model::Airframe& a, const WlsParams& params)
    : n_(a.n_rotors()), params_(params), B_(a.B()) {
  params_.validate();
  weights_ = params_.weights();
  const Vec3& I = a.body().inertia_kgm2;
  row_scale_ = Wrench(1.0 / a.body().mass_kg, 1.0 / I[0], 1.0 / I[1], 1.0 / I[2]);
  e_hat_ = RotorVector::Ones(n_);
  u_ = RotorVector::Constant(n_, 0.5);
  set_limits(a.speed_min_rpm(), a.speed_max_rpm());
  res_.u = u_;
  res_.omega_cmd_rpm = a.speed_max_rpm() * std::sqrt(0.5);
  res_.wrench = wrench_of(u_);
}

void WlsAllocator::set_limits(const RotorVector& min_rpm, const RotorVector& max_rpm) {
  model::Airframe::check_speed_limits(n_, min_rpm, max_rpm);
  w2max_ = max_rpm.cwiseProduct(max_rpm);
  u_min_.resize(n_);
  for (int i = 0; i < n_; ++i) {
    const double r = min_rpm[i] / max_rpm[i];
    u_min_[i] = r * r;
  }
  Bn_.resize(4, n_);
  for (int i = 0; i < n_; ++i) Bn_.col(i) = row_scale_.cwiseProduct(B_.col(i)) * w2max_[i];
  Be_ = Bn_;
  for (int i = 0; i < n_; ++i) Be_.col(i) = Bn_.col(i) * e_hat_[i];
}

void WlsAllocator::set_effectiveness(const RotorVector& e) {
  e_hat_ = e.cwiseMax(0.0).cwiseMin(1.0);
  for (int i = 0; i < n_; ++i) Be_.col(i) = Bn_.col(i) * e_hat_[i];
}

Wrench WlsAllocator::wrench_of(const RotorVector& u) const {
  return (Be_ * u).cwiseQuotient(row_scale_);
}

const WlsResult& WlsAllocator::allocate(const Wrench& wrench, const Wrench& weights,
                                        const RotorVector& u_pref) {
  const int n = n_;
  const double eps = params_.regularisation;
  const Wrench nu = row_scale_.cwiseProduct(wrench);
  const Wrench w2 = weights.cwiseProduct(weights);
  // H = Be^T W^2 Be + eps I, c = Be^T W^2 nu + eps u_pref; gradient g = H u - c.
  RotorMatrix H(n, n);
  H.noalias() = Be_.transpose() * w2.asDiagonal() * Be_;
  for (int i = 0; i < n; ++i) H(i, i) += eps;
  RotorVector c = Be_.transpose() * w2.cwiseProduct(nu);
  c += eps * u_pref;

  RotorVector u = u_.cwiseMax(u_min_).cwiseMin(RotorVector::Ones(n));
  // Working set: -1 at the lower bound, +1 at the upper, 0 free. Start with all free.
  int ws[kMaxRotors] = {};
  int free_idx[kMaxRotors];
  double p_free[kMaxRotors];
  RotorMatrix Hf(n, n);
  res_.converged = false;
  int it = 0;
  for (; it < params_.max_iterations; ++it) {
    const RotorVector g = H * u - c;
    int nf = 0;
    for (int i = 0; i < n; ++i)
      if (ws[i] == 0) free_idx[nf++] = i;
    // Newton step on the free variables: H_ff p = -g_f.
    for (int a = 0; a < nf; ++a) {
      p_free[a] = -g[free_idx[a]];
      for (int b = 0; b < nf; ++b) Hf(a, b) = H(free_idx[a], free_idx[b]);
    }
    if (nf > 0 && !cholesky_solve(Hf, nf, p_free)) break;
    // Largest step along p that keeps the free variables feasible.
    double alpha = 1.0;
    int block = -1, block_side = 0;
    for (int a = 0; a < nf; ++a) {
      const int i = free_idx[a];
      const double p = p_free[a];
      if (p > 0.0 && u[i] + p > 1.0) {
        const double s = (1.0 - u[i]) / p;
        if (s < alpha) {
          alpha = s;
          block = i;
          block_side = 1;
        }
      } else if (p < 0.0 && u[i] + p < u_min_[i]) {
        const double s = (u_min_[i] - u[i]) / p;
        if (s < alpha) {
          alpha = s;
          block = i;
          block_side = -1;
        }
      }
    }
    for (int a = 0; a < nf; ++a) u[free_idx[a]] += alpha * p_free[a];
    if (block >= 0) {
      ws[block] = block_side;
      u[block] = block_side > 0 ? 1.0 : u_min_[block];
      continue;
    }
    // Full step taken: check the multipliers of the active bounds.
    const RotorVector g2 = H * u - c;
    int worst = -1;
    double worst_lambda = 0.0;
    for (int i = 0; i < n; ++i) {
      if (ws[i] == 0) continue;
      const double lambda = ws[i] < 0 ? g2[i] : -g2[i];  // >= 0 at the optimum
      if (lambda < worst_lambda) {
        worst_lambda = lambda;
        worst = i;
      }
    }
    if (worst < 0) {
      res_.converged = true;
      break;
    }
    ws[worst] = 0;
  }
  u = u.cwiseMax(u_min_).cwiseMin(RotorVector::Ones(n));
  if (!u.allFinite()) u = u_;
  u_ = u;
  res_.u = u;
  res_.iterations = it;
  res_.omega_cmd_rpm = (u.cwiseProduct(w2max_)).cwiseSqrt();
  res_.wrench = wrench_of(u);
  return res_;
}

}  // namespace rotorftc::control::ftc
