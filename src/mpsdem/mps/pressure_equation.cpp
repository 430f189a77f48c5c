#include "mpsdem/mps/pressure_equation.hpp"

#include <omp.h>

#include <algorithm>
#include <stdexcept>

#include "mpsdem/mps/gradient_correction.hpp"

namespace mpsdem {

namespace {

// Rows: the unknowns, then the prescribed pressures (film particles; with a hydrostatic surface
// pressure also the fluid's free-surface particles, which are p = 0 and outside otherwise).
template <int D>
void number_unknowns(const ParticleSet<D>& ps, bool prescribed_surface, PressureSystem<D>& sys) {
  const std::size_t n = ps.size();
  sys.row_of.assign(n, -1);
  sys.particle_of.clear();
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < n; ++i) {
      if (ps.kind[i] == Kind::Dummy) continue;
      const bool prescribed = ps.film[i] || (prescribed_surface && ps.surface[i] && ps.kind[i] == Kind::Fluid);
      if (pass == 0 ? (ps.surface[i] || ps.film[i]) : !prescribed) continue;
      sys.row_of[i] = static_cast<std::int32_t>(sys.particle_of.size());
      sys.particle_of.push_back(static_cast<std::uint32_t>(i));
    }
    if (pass == 0) sys.unknowns = sys.particle_of.size();
  }
}

// visit(r, coef(r, f)) for every row r of D that sees fluid particle f (index - fluid_begin): from
// row f itself where f is a row (coef(r, f) = -coef(f, r) for a fluid row r), the rest from the
// kept-apart entries (DivergenceOperator::x_*).
template <int D, class Visit>
void for_each_in_column(const PressureSystem<D>& sys, std::size_t f, Visit&& visit) {
  const auto& op = sys.div;
  const std::size_t i = sys.fluid_begin + f;
  const std::int32_t rf = sys.row_of[i];
  if (rf >= 0) {
    const auto r = static_cast<std::size_t>(rf);
    for (std::size_t q = op.offsets[r]; q < op.offsets[r + 1]; ++q) {
      const std::uint32_t k = op.fluid[q];
      if (k == i) {
        visit(r, op.coef[q]);
        continue;
      }
      const std::int32_t rk = sys.row_of[k];
      if (rk >= 0) visit(static_cast<std::size_t>(rk), Vec<D>(-op.coef[q]));
    }
  }
  for (std::size_t q = op.x_offsets[f]; q < op.x_offsets[f + 1]; ++q) visit(static_cast<std::size_t>(op.x_row[q]), op.x_coef[q]);
}

// (D^T v) at fluid particle f: the sum over the rows r that see f and that `take(r)` of
// value(r) coef(r, f).
template <int D, class Take, class Value>
Vec<D> column_sum(const PressureSystem<D>& sys, std::size_t f, Take&& take, Value&& value) {
  Vec<D> g = Vec<D>::Zero();
  for_each_in_column(sys, f, [&](std::size_t r, const Vec<D>& c) {
    if (take(r)) g += value(r) * c;
  });
  return g;
}

// C_f g: the gradient correction of fluid particle f (identity when none is set).
template <int D>
Vec<D> corrected(const PressureSystem<D>& sys, std::size_t f, const Vec<D>& g) {
  return sys.correction.empty() ? g : Vec<D>(sys.correction[f] * g);
}

// The entries of D that column_sum cannot read from the fluid particle's own row.
template <int D>
void keep_apart_entries(const ParticleSet<D>& ps, PressureSystem<D>& sys) {
  auto& op = sys.div;
  const std::size_t fb = ps.fluid_begin;
  const std::size_t nf = ps.size() - fb;
  const std::size_t all_rows = sys.particle_of.size();
  auto apart = [&](std::size_t r, std::uint32_t k) {
    const std::uint32_t i = sys.particle_of[r];
    return k != i && (!ps.is_fluid(i) || sys.row_of[k] < 0);
  };
  op.x_offsets.assign(nf + 1, 0);
  for (std::size_t r = 0; r < all_rows; ++r) {
    for (std::size_t q = op.offsets[r]; q < op.offsets[r + 1]; ++q) {
      if (apart(r, op.fluid[q])) ++op.x_offsets[op.fluid[q] - fb + 1];
    }
  }
  for (std::size_t f = 0; f < nf; ++f) op.x_offsets[f + 1] += op.x_offsets[f];
  op.x_row.resize(op.x_offsets[nf]);
  op.x_coef.resize(op.x_offsets[nf]);
  std::vector<std::size_t> fill(op.x_offsets.begin(), op.x_offsets.end() - 1);
  for (std::size_t r = 0; r < all_rows; ++r) {
    for (std::size_t q = op.offsets[r]; q < op.offsets[r + 1]; ++q) {
      if (!apart(r, op.fluid[q])) continue;
      const std::size_t pos = fill[op.fluid[q] - fb]++;
      op.x_row[pos] = static_cast<std::uint32_t>(r);
      op.x_coef[pos] = op.coef[q];
    }
  }
}

// Rows of D: the coefficient of each fluid velocity in eq. 5 at the unknown particle.
template <int D>
void build_divergence_operator(const ParticleSet<D>& ps, const NeighborList& nl, const Kernel& w,
                               double n0, PressureSystem<D>& sys, bool pairs, bool normal_wall_pairs) {
  auto& op = sys.div;
  const std::size_t rows = sys.particle_of.size();  // unknown and prescribed rows
  op.offsets.assign(rows + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t i = sys.particle_of[r];
    std::size_t count = ps.is_fluid(i) ? 1 : 0;
    for (std::uint32_t j : nl.of(i)) {
      count += static_cast<std::size_t>(ps.is_fluid(j) & (w((ps.x[j] - ps.x[i]).norm()) > 0.0));
    }
    op.offsets[r + 1] = count;
  }
  for (std::size_t r = 0; r < rows; ++r) op.offsets[r + 1] += op.offsets[r];
  op.fluid.resize(op.offsets[rows]);
  op.coef.resize(op.offsets[rows]);
  const double c = D / n0;
#pragma omp parallel for schedule(static)
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t i = sys.particle_of[r];
    std::size_t k = op.offsets[r];
    const std::size_t end = op.offsets[r + 1];
    Vec<D> self = Vec<D>::Zero();
    std::size_t self_pos = ps.is_fluid(i) ? k++ : 0;
    for (std::uint32_t j : nl.of(i)) {
      const Vec<D> rij = ps.x[j] - ps.x[i];
      const double d2 = rij.squaredNorm();
      const double wij = w(std::sqrt(d2));
      const Vec<D> plain = (c * wij / d2) * pair_offset(ps, i, j, rij, pairs && normal_wall_pairs);
      // As pair_weighted_divergence computes it, bit for bit: K_ij = K_ji keeps e antisymmetric.
      const Vec<D> e = pairs ? Vec<D>(pair_weight(ps, sys.pair_correction, i, j) * plain) : plain;
      self -= e;  // the -u_i part sums over neighbours of every kind (0 beyond re)
      // Written in place and kept only for a fluid neighbour inside re (no branch on the
      // distance; the count pass above made room for exactly those).
      if (k < end) {
        op.fluid[k] = j;
        op.coef[k] = e;
      }
      k += static_cast<std::size_t>(ps.is_fluid(j) & (wij > 0.0));
    }
    if (ps.is_fluid(i)) {
      op.fluid[self_pos] = static_cast<std::uint32_t>(i);
      op.coef[self_pos] = self;
    }
  }
}

// The diagonal of the decoupled rows: the compact operator's diagonal in the interior
// ((1 + beta) 2d / lambda at re_density), so that an AMG hierarchy sees one scale in all rows;
// with 1 instead, a particle that turns from unknown into free surface between two hierarchy
// rebuilds spoils the reused preconditioner (iterations grew tenfold within 10 steps).
template <int D>
double identity_diagonal(const MpsParameters<D>& params) {
  const double beta = params.pressure_operator == PressureOperator::Consistent ? params.laplacian_weight : 0.0;
  return (1.0 + beta) * 2.0 * D / params.density_constants.lambda;
}

// b and the warm start x of the consistent system without its matrix: the prescribed (film)
// pressures' share of D D^T p and of the stabiliser moved to the right-hand side, as the
// assembled path does entry by entry.
template <int D>
void assemble_right_hand_side(const ParticleSet<D>& ps, const NeighborList& near, const Kernel& w_lap,
                              double c_lap, const PressureSource& src, const std::vector<double>& divergence,
                              PressureSystem<D>& sys) {
  const std::size_t rows = sys.unknowns;
  const bool prescribed = sys.particle_of.size() > rows;
  const auto& op = sys.div;
  const std::size_t fb = sys.fluid_begin;
  const std::size_t nf = ps.size() - fb;
  std::vector<Vec<D>> g_prescribed;  // D^T over the prescribed rows: their pressures' gradient
  if (prescribed) {
    g_prescribed.assign(nf, Vec<D>::Zero());
#pragma omp parallel for schedule(static)
    for (std::size_t f = 0; f < nf; ++f) {
      g_prescribed[f] = corrected(sys, f, column_sum(
          sys, f, [&](std::size_t r) { return r >= rows; },
          [&](std::size_t r) { return ps.p[sys.particle_of[r]]; }));
    }
  }
  const std::size_t slots = sys.slot_particle.size();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < slots; ++k) {
    const std::size_t i = sys.slot_particle[k];
    const std::int32_t ri = sys.row_of[i];
    const auto e = static_cast<Eigen::Index>(k);
    if (ri < 0 || static_cast<std::size_t>(ri) >= rows) {
      sys.b[e] = 0.0;
      sys.x[e] = 0.0;
      continue;
    }
    double known = 0.0;
    if (prescribed) {
      const std::size_t r = static_cast<std::size_t>(ri);
      for (std::size_t q = op.offsets[r]; q < op.offsets[r + 1]; ++q) known -= op.coef[q].dot(g_prescribed[op.fluid[q] - fb]);
      for (std::uint32_t j : near.of(i)) {
        const std::int32_t rj = sys.row_of[j];
        if (rj < 0 || static_cast<std::size_t>(rj) < rows) continue;
        known += c_lap * w_lap((ps.x[j] - ps.x[i]).norm()) * ps.p[j];
      }
    }
    sys.b[e] = -mixed_source(src, divergence[i], ps.n[i]) + known;
    sys.x[e] = ps.p_solved[i];  // unclamped: a clamped guess starts CG 10x further off
  }
}

}  // namespace

template <int D>
void system_divergence(const ParticleSet<D>& ps, const NeighborList& near, const MpsParameters<D>& params,
                       const std::vector<Vec<D>>& u, PressureSystem<D>& sys, std::vector<double>& out) {
  if (params.pressure_operator == PressureOperator::Consistent &&
      params.gradient_correction == GradientCorrection::MomentMatrixPairs) {
    moment_matrix_correction(ps, near, params.w_density, params.n0(), sys.pair_correction, params.normal_wall_pairs,
                             params.plain_gradient_near_surface);
    pair_weighted_divergence(ps, near, params.w_density, params.n0(), sys.pair_correction, u, out,
                             params.normal_wall_pairs);
    return;
  }
  sys.pair_correction.clear();
  out.resize(ps.size());
  divergence(ps, near, params.w_density, params.n0(), Range{0, ps.size()}, kAllKinds, u, out);
}

template <int D>
void assemble_pressure_system(const ParticleSet<D>& ps, const NeighborList& near, const NeighborList& nl,
                              const MpsParameters<D>& params, double dt,
                              const std::vector<double>& divergence, PressureSystem<D>& sys,
                              bool with_matrix) {
  number_unknowns(ps, params.surface_pressure_hydrostatic, sys);
  const std::size_t rows = sys.unknowns;
  const std::size_t all_rows = sys.particle_of.size();
  const bool consistent = params.pressure_operator == PressureOperator::Consistent;
  const double beta = consistent ? params.laplacian_weight : 1.0;
  // The eq. 6 part: for the consistent operator a stabiliser at re_density (the compact
  // operator's stencil, inside D D^T's: no extra non-zeros, and the matrix-free product needs no
  // second matrix), for the paper's operator eq. 6 itself at re_laplacian.
  if (!consistent) with_matrix = true;
  const LatticeConstants& lc = consistent ? params.density_constants : params.laplacian_constants;
  const double c_lap = beta * 2.0 * D / (lc.n0 * lc.lambda);
  const Kernel& w_lap = consistent ? params.w_density : params.w_laplacian;
  const NeighborList& lap_list = consistent ? near : nl;

  // The transpose of D, for the assembled matrix only: for each fluid particle, the rows (and
  // coefficients) that see it.
  std::vector<std::size_t> t_off;
  std::vector<std::uint32_t> t_row;
  std::vector<Vec<D>> t_coef;
  const std::size_t fb = ps.fluid_begin;
  const std::size_t nf = ps.size() - fb;
  const bool pairs = consistent && params.gradient_correction == GradientCorrection::MomentMatrixPairs;
  if (pairs && sys.pair_correction.size() != nf) {
    throw std::logic_error("assemble_pressure_system: moment_matrix_pairs needs system_divergence first");
  }
  if (consistent) {
    build_divergence_operator(ps, near, params.w_density, params.n0(), sys, pairs, params.normal_wall_pairs);
    keep_apart_entries(ps, sys);
  }
  if (consistent && params.gradient_correction == GradientCorrection::MomentMatrix) {
    moment_matrix_correction(ps, near, params.w_density, params.n0(), sys.correction, false,
                             params.plain_gradient_near_surface);
  } else {
    sys.correction.clear();
  }
  if (consistent && with_matrix) {
    const auto& op = sys.div;
    t_off.assign(nf + 1, 0);
    for (std::uint32_t f : op.fluid) ++t_off[f - fb + 1];
    for (std::size_t f = 0; f < nf; ++f) t_off[f + 1] += t_off[f];
    t_row.resize(op.fluid.size());
    t_coef.resize(op.fluid.size());
    std::vector<std::size_t> fill(t_off.begin(), t_off.end() - 1);
    for (std::size_t r = 0; r < all_rows; ++r) {
      for (std::size_t k = op.offsets[r]; k < op.offsets[r + 1]; ++k) {
        const std::size_t pos = fill[op.fluid[k] - fb]++;
        t_row[pos] = static_cast<std::uint32_t>(r);
        t_coef[pos] = op.coef[k];
      }
    }
  }

  // The linear system has one row per non-dummy particle, in particle order (so its size and
  // numbering only change when particles do, and a solver may reuse its setup across steps):
  // the unknowns' rows carry eq. 8, the others are decoupled (see identity_diagonal).
  const std::size_t n = ps.size();
  sys.slot_of.assign(n, -1);
  auto& slot_particle = sys.slot_particle;
  slot_particle.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (ps.kind[i] == Kind::Dummy) continue;
    sys.slot_of[i] = static_cast<std::int32_t>(slot_particle.size());
    slot_particle.push_back(static_cast<std::uint32_t>(i));
  }
  const std::size_t slots = slot_particle.size();
  sys.fluid_begin = fb;
  sys.stabiliser_share = consistent ? beta / (1.0 + beta) : 0.0;
  sys.assembled = with_matrix;
  sys.identity_diagonal = identity_diagonal(params);
  sys.b.resize(static_cast<Eigen::Index>(slots));
  sys.x.resize(static_cast<Eigen::Index>(slots));
  const PressureSource src{params.density, dt, params.gamma_at(dt), params.n0(), params.expansion_weight};
  if (!with_matrix) {
    sys.a = CsrMatrix();  // not kept: its memory is most of the solver's
    assemble_right_hand_side(ps, near, w_lap, c_lap, src, divergence, sys);
    return;
  }

  // Row-by-row accumulation (Gustavson): A = D D^T + c_lap * (eq. 6 pattern), straight into CSR.
  // One pass: blocks of rows (dynamically shared among threads) write their sorted entries into
  // their own buffer; the CSR arrays are then filled from the buffers.
  constexpr std::size_t kBlock = 256;
  const std::size_t blocks = (slots + kBlock - 1) / kBlock;
  std::vector<std::vector<std::pair<int, double>>> block_entries(blocks);
  std::vector<int> outer(slots + 1, 0);
#pragma omp parallel
  {
    std::vector<int> mark(rows, -1);
    std::vector<double> value(rows, 0.0);
    std::vector<int> cols;
    std::vector<std::pair<int, double>> entries;
#pragma omp for schedule(dynamic, 1)
    for (std::size_t blk = 0; blk < blocks; ++blk) {
      auto& out = block_entries[blk];
      for (std::size_t k = blk * kBlock; k < std::min(slots, (blk + 1) * kBlock); ++k) {
        const std::size_t i = slot_particle[k];
        const std::int32_t ri = sys.row_of[i];
        if (ri < 0 || static_cast<std::size_t>(ri) >= rows) {
          // p = 0 (free surface, dry wall) or prescribed (film): a decoupled row solved to 0
          // (the prescribed values are already on the right-hand side of their neighbours and
          // are read from the particles, not from the solution).
          out.emplace_back(static_cast<int>(k), sys.identity_diagonal);
          outer[k + 1] = 1;
          sys.b[static_cast<Eigen::Index>(k)] = 0.0;
          sys.x[static_cast<Eigen::Index>(k)] = 0.0;
          continue;
        }
        const std::size_t r = static_cast<std::size_t>(ri);
        cols.clear();
        auto add = [&](std::size_t c, double a) {
          if (mark[c] != static_cast<int>(r)) {
            mark[c] = static_cast<int>(r);
            cols.push_back(static_cast<int>(c));
            value[c] = a;
          } else {
            value[c] += a;
          }
        };
        add(r, 0.0);
        double known = 0.0;  // prescribed pressures moved to the right-hand side
        if (consistent) {
          const auto& op = sys.div;
          for (std::size_t e = op.offsets[r]; e < op.offsets[r + 1]; ++e) {
            const std::size_t f = op.fluid[e] - fb;
            for (std::size_t q = t_off[f]; q < t_off[f + 1]; ++q) {
              const double a = op.coef[e].dot(corrected(sys, f, t_coef[q]));
              if (t_row[q] < rows) {
                add(t_row[q], a);
              } else {
                known -= a * ps.p[sys.particle_of[t_row[q]]];
              }
            }
          }
        }
        if (c_lap > 0.0) {
          double diag = 0.0;
          for (std::uint32_t j : lap_list.of(i)) {
            if (ps.kind[j] == Kind::Dummy) continue;
            const double wij = w_lap((ps.x[j] - ps.x[i]).norm());
            if (wij == 0.0) continue;
            diag += wij;
            const std::int32_t rj = sys.row_of[j];
            if (rj < 0) continue;  // p_j = 0
            if (static_cast<std::size_t>(rj) < rows) {
              add(static_cast<std::size_t>(rj), -c_lap * wij);
            } else {
              known += c_lap * wij * ps.p[j];
            }
          }
          value[r] += c_lap * diag;
        }
        entries.clear();
        for (int c : cols) entries.emplace_back(sys.slot_of[sys.particle_of[static_cast<std::size_t>(c)]], value[c]);
        std::sort(entries.begin(), entries.end());
        out.insert(out.end(), entries.begin(), entries.end());
        outer[k + 1] = static_cast<int>(entries.size());
        // div u = target after the correction, written as -(D grad)p = -source: A p = -source.
        sys.b[static_cast<Eigen::Index>(k)] = -mixed_source(src, divergence[i], ps.n[i]) + known;
        sys.x[static_cast<Eigen::Index>(k)] = ps.p_solved[i];
      }
    }
  }
  for (std::size_t k = 0; k < slots; ++k) outer[k + 1] += outer[k];
  sys.a.resize(static_cast<Eigen::Index>(slots), static_cast<Eigen::Index>(slots));
  sys.a.resizeNonZeros(outer[slots]);
  std::copy(outer.begin(), outer.end(), sys.a.outerIndexPtr());
  int* a_cols = sys.a.innerIndexPtr();
  double* a_vals = sys.a.valuePtr();
#pragma omp parallel for schedule(static)
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    int pos = outer[blk * kBlock];
    for (const auto& [c, v] : block_entries[blk]) {
      a_cols[pos] = c;
      a_vals[pos] = v;
      ++pos;
    }
  }
}

template <int D>
void assemble_compact_operator(const ParticleSet<D>& ps, const NeighborList& near,
                               const MpsParameters<D>& params, PressureSystem<D>& sys) {
  const std::size_t rows = sys.unknowns;
  const std::size_t slots = sys.slot_particle.size();
  const auto& dc = params.density_constants;
  const double beta = params.pressure_operator == PressureOperator::Consistent ? params.laplacian_weight : 0.0;
  const double c = (1.0 + beta) * 2.0 * D / (dc.n0 * dc.lambda);
  const Kernel& w = params.w_density;
  const auto& slot_particle = sys.slot_particle;
  auto unknown = [&](std::size_t i) {
    const std::int32_t r = sys.row_of[i];
    return r >= 0 && static_cast<std::size_t>(r) < rows;
  };
  // Two passes over the near list: the row lengths, then the entries in place.
  auto& m = sys.compact;
  m.resize(static_cast<Eigen::Index>(slots), static_cast<Eigen::Index>(slots));
  int* outer = m.outerIndexPtr();
  outer[0] = 0;
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < slots; ++k) {
    const std::size_t i = slot_particle[k];
    int count = 1;
    if (unknown(i)) {
      for (std::uint32_t j : near.of(i)) {
        count += unknown(j) & ((ps.x[j] - ps.x[i]).squaredNorm() < w.re * w.re);
      }
    }
    outer[k + 1] = count;
  }
  for (std::size_t k = 0; k < slots; ++k) outer[k + 1] += outer[k];
  m.resizeNonZeros(outer[slots]);
  int* cols = m.innerIndexPtr();
  double* vals = m.valuePtr();
#pragma omp parallel
  {
  std::vector<std::pair<int, double>> row;
#pragma omp for schedule(static)
  for (std::size_t k = 0; k < slots; ++k) {
    const std::size_t i = slot_particle[k];
    int pos = outer[k];
    double diag = sys.identity_diagonal;  // the decoupled rows (p = 0, prescribed), as in A
    if (unknown(i)) {
      diag = 0.0;
      for (std::uint32_t j : near.of(i)) {
        if (ps.kind[j] == Kind::Dummy) continue;
        const double d2 = (ps.x[j] - ps.x[i]).squaredNorm();
        const double wij = w(std::sqrt(d2));  // 0 from re on
        diag += wij;  // neighbours at p = 0 or prescribed: Dirichlet, on the diagonal only
        // Written in place, kept (pos advanced) for an unknown inside re: no branch on the
        // distance, and within the row (its diagonal's place comes after the kept entries).
        cols[pos] = sys.slot_of[j];
        vals[pos] = -c * wij;
        pos += unknown(j) & (d2 < w.re * w.re);
      }
      diag = diag > 0.0 ? c * diag : 1.0;  // an unknown without neighbours: any positive value
    }
    cols[pos] = static_cast<int>(k);
    vals[pos++] = diag;
    // In each row the diagonal first, then the other columns sorted: hypre's layout, so that the
    // AMG preconditioner can use this matrix in place (the neighbour list's order is not the
    // slots' order).
    row.clear();
    for (int q = outer[k]; q < pos; ++q) row.emplace_back(cols[q], vals[q]);
    const int self = static_cast<int>(k);
    std::sort(row.begin(), row.end(), [self](const auto& a, const auto& b) {
      return std::make_pair(a.first != self, a.first) < std::make_pair(b.first != self, b.first);
    });
    int q = outer[k];
    for (const auto& [col, v] : row) {
      cols[q] = col;
      vals[q++] = v;
    }
  }
  }
}

template <int D>
void apply_pressure_operator(const PressureSystem<D>& sys, const Eigen::VectorXd& x, Eigen::VectorXd& y,
                             std::vector<Vec<D>>& scratch) {
  const std::size_t rows = sys.unknowns;
  const auto& op = sys.div;
  const std::size_t nf = op.x_offsets.size() - 1;
  const std::size_t fb = sys.fluid_begin;
  // g = D^T x over the unknown rows: the (negative) pressure gradient at every fluid particle.
  // column_sum's sum, with x gathered by particle first (0 off the unknowns): the same terms in
  // the same order, each term of a particle that is not an unknown now an exact 0.
  const std::size_t n = sys.row_of.size();
  auto& xp = sys.x_by_particle;
  xp.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t r = sys.row_of[i];
    xp[i] = r >= 0 && static_cast<std::size_t>(r) < rows ? x[sys.slot_of[i]] : 0.0;
  }
  scratch.resize(nf);
#pragma omp parallel for schedule(static)
  for (std::size_t f = 0; f < nf; ++f) {
    const std::size_t i = fb + f;
    const std::int32_t rf = sys.row_of[i];
    Vec<D> g = Vec<D>::Zero();
    if (rf >= 0) {  // row f: its own entry first (build_divergence_operator), then -coef(f, k)
      const auto r = static_cast<std::size_t>(rf);
      const std::size_t first = op.offsets[r];
      g += xp[i] * op.coef[first];
      for (std::size_t q = first + 1; q < op.offsets[r + 1]; ++q) g -= xp[op.fluid[q]] * op.coef[q];
    }
    for (std::size_t q = op.x_offsets[f]; q < op.x_offsets[f + 1]; ++q) g += xp[sys.particle_of[op.x_row[q]]] * op.x_coef[q];
    scratch[f] = corrected(sys, f, g);
  }
  // The stabiliser is beta / (1 + beta) of the compact operator on the unknowns' rows (its
  // product in the same pass).
  const std::size_t slots = sys.slot_particle.size();
  y.resize(static_cast<Eigen::Index>(slots));
  const int* c_outer = sys.compact.outerIndexPtr();
  const int* c_inner = sys.compact.innerIndexPtr();
  const double* c_value = sys.compact.valuePtr();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < slots; ++k) {
    const std::int32_t r = sys.row_of[sys.slot_particle[k]];
    const auto e = static_cast<Eigen::Index>(k);
    if (r < 0 || static_cast<std::size_t>(r) >= rows) {
      y[e] = sys.identity_diagonal * x[e];
      continue;
    }
    double stabiliser = 0.0;
    for (int q = c_outer[k]; q < c_outer[k + 1]; ++q) stabiliser += c_value[q] * x[c_inner[q]];
    double dd = 0.0;
    for (std::size_t q = op.offsets[static_cast<std::size_t>(r)]; q < op.offsets[static_cast<std::size_t>(r) + 1]; ++q) {
      dd += op.coef[q].dot(scratch[op.fluid[q] - fb]);
    }
    y[e] = sys.stabiliser_share * stabiliser + dd;
  }
}

template <int D>
void assemble_sparsified_operator(const PressureSystem<D>& sys, CsrMatrix& m) {
  m = sys.compact;  // the pattern, and the decoupled rows as they are
  const std::size_t rows = sys.unknowns;
  const std::size_t slots = sys.slot_particle.size();
  const int* outer = m.outerIndexPtr();
  const int* inner = m.innerIndexPtr();
  double* value = m.valuePtr();
  const double* compact = sys.compact.valuePtr();
  const auto& op = sys.div;
  const std::size_t fb = sys.fluid_begin;
#pragma omp parallel
  {
    std::vector<int> at(slots, -1);  // column slot -> its entry in the current row
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < slots; ++k) {
      const std::int32_t r = sys.row_of[sys.slot_particle[k]];
      if (r < 0 || static_cast<std::size_t>(r) >= rows) continue;
      for (int q = outer[k]; q < outer[k + 1]; ++q) at[static_cast<std::size_t>(inner[q])] = q;
      double dropped = 0.0;
      auto add = [&](std::size_t column_slot, double a) {
        const int q = at[column_slot];
        if (q >= 0) {
          value[q] += a;
        } else {
          dropped += a;
        }
      };
      if (sys.assembled) {
        for (int q = outer[k]; q < outer[k + 1]; ++q) value[q] = 0.0;
        for (CsrMatrix::InnerIterator it(sys.a, static_cast<Eigen::Index>(k)); it; ++it) {
          add(static_cast<std::size_t>(it.col()), it.value());
        }
      } else {
        // A = D D^T + the stabiliser's share of the compact operator (apply_pressure_operator).
        for (int q = outer[k]; q < outer[k + 1]; ++q) value[q] = sys.stabiliser_share * compact[q];
        const auto row = static_cast<std::size_t>(r);
        for (std::size_t e = op.offsets[row]; e < op.offsets[row + 1]; ++e) {
          const std::size_t f = op.fluid[e] - fb;
          const Vec<D> c = corrected(sys, f, op.coef[e]);  // C symmetric: c . C c2 = C c . c2
          for_each_in_column(sys, f, [&](std::size_t r2, const Vec<D>& c2) {
            if (r2 < rows) add(static_cast<std::size_t>(sys.slot_of[sys.particle_of[r2]]), c.dot(c2));
          });
        }
      }
      value[outer[k]] += dropped;  // the diagonal comes first in each row
      for (int q = outer[k]; q < outer[k + 1]; ++q) at[static_cast<std::size_t>(inner[q])] = -1;
    }
  }
}

template <int D>
void pressure_gradient(const ParticleSet<D>& ps, const NeighborList& near,
                       const MpsParameters<D>& params, const PressureSystem<D>& sys,
                       std::vector<Vec<D>>& grad) {
  const std::size_t n = ps.size();
  const std::size_t fb = ps.fluid_begin;
  if (params.pressure_operator == PressureOperator::Laplacian) {
    gradient(ps, near, params.w_density, params.n0(), Range{fb, n}, kAllKinds, ps.p, grad);
  } else {
    // -D^T p over every row, per fluid particle (deterministic order).
#pragma omp parallel for schedule(static)
    for (std::size_t f = 0; f < n - fb; ++f) {
      grad[fb + f] = -corrected(sys, f, column_sum(
          sys, f, [](std::size_t) { return true; }, [&](std::size_t r) { return ps.p[sys.particle_of[r]]; }));
    }
  }
  if (!params.clamp_negative_pressure && params.tensile_control) {
    switch_tensile_pairs(ps, near, params, grad, sys.correction.empty() ? nullptr : &sys.correction,
                         sys.pair_correction.empty() ? nullptr : &sys.pair_correction);
  }
}

template <int D>
void switch_tensile_pairs(const ParticleSet<D>& ps, const NeighborList& near, const MpsParameters<D>& params,
                          std::vector<Vec<D>>& grad, const std::vector<Mat<D>>* correction,
                          const std::vector<Mat<D>>* pair_correction) {
  // (p_j - p_i) = (p_j + p_i) - 2 p_i: subtract 2 p_i d/n0 sum_j r_ij W / r^2 over the same
  // neighbours as eq. 4 (every kind within re_density).
  const double c = 2.0 * D / params.n0();
#pragma omp parallel for schedule(static)
  for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
    if (!(ps.p[i] < 0.0)) continue;
    // Not beside the free surface (as Sun et al. 2018): there the (p_j - p_i) form, blind to the
    // missing neighbours and not the adjoint of the divergence, can run away (a particle at the
    // water's top beside a wall went 1.4 times more negative every step, to -335 kPa in 1 ms).
    bool beside_surface = ps.surface[i] != 0;
    for (std::uint32_t j : near.of(i)) beside_surface = beside_surface || (ps.kind[j] == Kind::Fluid && ps.surface[j]);
    if (beside_surface) continue;
    Vec<D> s = Vec<D>::Zero();
    for (std::uint32_t j : near.of(i)) {
      const Vec<D> rij = ps.x[j] - ps.x[i];
      const double d2 = rij.squaredNorm();
      const double wij = params.w_density(std::sqrt(d2));
      if (wij == 0.0) continue;
      s += pair_correction
               ? Vec<D>(pair_weight(ps, *pair_correction, i, j) * (wij / d2 * pair_offset(ps, i, j, rij, params.normal_wall_pairs)))
               : Vec<D>(wij / d2 * rij);
    }
    if (correction) s = (*correction)[i - ps.fluid_begin] * s;  // grad holds C times the sum
    grad[i] -= c * ps.p[i] * s;
  }
}

template void system_divergence<2>(const ParticleSet<2>&, const NeighborList&, const MpsParameters<2>&,
                                   const std::vector<Vec<2>>&, PressureSystem<2>&, std::vector<double>&);
template void system_divergence<3>(const ParticleSet<3>&, const NeighborList&, const MpsParameters<3>&,
                                   const std::vector<Vec<3>>&, PressureSystem<3>&, std::vector<double>&);
template void assemble_pressure_system<2>(const ParticleSet<2>&, const NeighborList&, const NeighborList&,
                                          const MpsParameters<2>&, double, const std::vector<double>&,
                                          PressureSystem<2>&, bool);
template void assemble_pressure_system<3>(const ParticleSet<3>&, const NeighborList&, const NeighborList&,
                                          const MpsParameters<3>&, double, const std::vector<double>&,
                                          PressureSystem<3>&, bool);
template void apply_pressure_operator<2>(const PressureSystem<2>&, const Eigen::VectorXd&, Eigen::VectorXd&,
                                         std::vector<Vec<2>>&);
template void apply_pressure_operator<3>(const PressureSystem<3>&, const Eigen::VectorXd&, Eigen::VectorXd&,
                                         std::vector<Vec<3>>&);
template void assemble_sparsified_operator<2>(const PressureSystem<2>&, CsrMatrix&);
template void assemble_sparsified_operator<3>(const PressureSystem<3>&, CsrMatrix&);
template void assemble_compact_operator<2>(const ParticleSet<2>&, const NeighborList&, const MpsParameters<2>&, PressureSystem<2>&);
template void assemble_compact_operator<3>(const ParticleSet<3>&, const NeighborList&, const MpsParameters<3>&, PressureSystem<3>&);
template void switch_tensile_pairs<2>(const ParticleSet<2>&, const NeighborList&, const MpsParameters<2>&,
                                      std::vector<Vec<2>>&, const std::vector<Mat<2>>*, const std::vector<Mat<2>>*);
template void switch_tensile_pairs<3>(const ParticleSet<3>&, const NeighborList&, const MpsParameters<3>&,
                                      std::vector<Vec<3>>&, const std::vector<Mat<3>>*, const std::vector<Mat<3>>*);
template void pressure_gradient<2>(const ParticleSet<2>&, const NeighborList&, const MpsParameters<2>&,
                                   const PressureSystem<2>&, std::vector<Vec<2>>&);
template void pressure_gradient<3>(const ParticleSet<3>&, const NeighborList&, const MpsParameters<3>&,
                                   const PressureSystem<3>&, std::vector<Vec<3>>&);

}  // namespace mpsdem
