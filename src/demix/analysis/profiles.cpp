#include "demix/analysis/profiles.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <unordered_map>

#include "demix/analysis/momentum_balance.hpp"
#include "demix/core/atomic_file.hpp"
#include "demix/core/error.hpp"

namespace demix::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Entry {
  std::size_t particle;
  int bin;
  double vol;
};

/// Running time sums of one species in one bin.
struct Acc {
  double vol = 0.0;              // Σ over frames of Σ_j V_ij
  int frames = 0;                // frames with particles of this species in the bin
  std::array<double, 3> mean{};  // Σ over frames of the snapshot means [3.17]
  Sym6 corr{};                   // Σ over frames of the snapshot correlations [3.18]
};

void init(SpeciesProfile& s, const std::string& name, std::size_t n) {
  s.name = name;
  s.f.assign(n, kNaN);
  s.phi.assign(n, kNaN);
  s.T.assign(n, kNaN);
  s.vel.assign(n, {kNaN, kNaN, kNaN});
  s.corr.assign(n, {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN});
  s.flux.assign(n, {kNaN, kNaN, kNaN});
  s.sigma_c.assign(n, {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN});
  s.sigma_k.assign(n, {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN});
  s.psi_c.assign(n, kNaN);
  s.psi_k.assign(n, kNaN);
  s.R_c.assign(n, kNaN);
  s.R_k.assign(n, kNaN);
}

double Phi(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

/// (bin, weight) of a contact's branch segment from a to a + b smeared by the Gaussian kernel of
/// standard deviation W along the binned (slab) axis; periodic images included. The weights of
/// all bins of an unbounded (or periodic, whole-period) range sum to 1 (to Φ(−8) ≈ 6e-16).
void kernel_parts(const Bins& bins, const Vec3& a, const Vec3& b, double W, std::vector<std::pair<int, double>>& out) {
  const int ax = static_cast<int>(bins.axis);
  const double s0 = a[ax], ds = b[ax], w = (bins.hi - bins.lo) / bins.n;
  const double smin = std::min(s0, s0 + ds) - 8.0 * W, smax = std::max(s0, s0 + ds) + 8.0 * W;
  std::vector<double> shifts{0.0};
  if (bins.periodic && bins.period > 0.0) {
    shifts.clear();
    const double m0 = std::floor((bins.lo - smax) / bins.period), m1 = std::ceil((bins.hi - smin) / bins.period);
    for (double m = m0; m <= m1; m += 1.0) shifts.push_back(m * bins.period);
  }
  for (double sh : shifts) {
    const int k0 = std::max(0, static_cast<int>(std::floor((smin + sh - bins.lo) / w)));
    const int k1 = std::min(bins.n - 1, static_cast<int>(std::floor((smax + sh - bins.lo) / w)));
    if (k0 > k1) continue;
    double below = kernel_below(bins.edge(k0), s0 + sh, ds, W);
    for (int k = k0; k <= k1; ++k) {
      const double above = kernel_below(bins.edge(k + 1), s0 + sh, ds, W);
      if (above > below) out.emplace_back(k, above - below);
      below = above;
    }
  }
}

/// Fig 6.6a's small and large species of a two-species mixture: {s, l} (indices of `two`, as
/// species indices) by the mean radius of the counted particles of each over every frame of the
/// data; none when the means are equal (to 1e-9 relative), a species has no counted particle, or
/// a species is itself named ss, sl or ll (its own column would share the alias's name).
std::optional<std::array<std::size_t, 2>> small_and_large(const Dataset& d, const ProfileOptions& o,
                                                          const std::array<std::size_t, 2>& two) {
  for (const std::size_t s : two) {
    const std::string& n = d.species_names[s];
    if (n == "ss" || n == "sl" || n == "ll") return std::nullopt;
  }
  std::array<double, 2> sum{0.0, 0.0}, count{0.0, 0.0};
  for (const Frame& f : d.frames) {
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (!(o.include_fixed || f.motion[i] < 0)) continue;
      for (std::size_t q = 0; q < 2; ++q) {
        if (static_cast<std::size_t>(f.species[i]) != two[q]) continue;
        sum[q] += f.radius[i];
        count[q] += 1.0;
      }
    }
  }
  if (count[0] == 0.0 || count[1] == 0.0) return std::nullopt;
  const double r0 = sum[0] / count[0], r1 = sum[1] / count[1];
  if (!(std::fabs(r0 - r1) > 1e-9 * std::max(r0, r1))) return std::nullopt;
  return r0 < r1 ? std::array<std::size_t, 2>{two[0], two[1]} : std::array<std::size_t, 2>{two[1], two[0]};
}

}  // namespace

double kernel_below(double e, double s0, double ds, double W) {
  const double x1 = (e - s0) / W;
  if (std::fabs(ds) < 1e-7 * W) return Phi(x1 - 0.5 * ds / W);
  // Mostly above the segment: 1 − the mirror image, where G is small and exact (no cancellation).
  if (x1 - 0.5 * ds / W > 0.0) return 1.0 - kernel_below(-e, -s0, -ds, W);
  // ∫₀¹ Φ(x1 − t ds/W) dt = (W/ds) [G(x1) − G(x1 − ds/W)], G(x) = x Φ(x) + φ(x), G' = Φ.
  auto G = [](double x) { return x * Phi(x) + std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi); };
  const double x0 = x1 - ds / W;
  return (G(x1) - G(x0)) * W / ds;
}

Profiles compute_profiles(const Dataset& d, const ProfileOptions& o) {
  const Bins& bins = o.bins;
  const auto nb = static_cast<std::size_t>(bins.count());
  const bool slabs_1d = bins.axis != Axis::r && bins.n2 == 0;
  // 1-D slabs, optionally restricted to a height layer (--z-range): the rheology and balance
  // columns differentiate along the binned axis, within the layer.
  const bool slab_layers = bins.axis != Axis::r && (bins.n2 == 0 || bins.restrict_only);
  if (o.method == StressMethod::kernel) {
    if (!(o.kernel_width > 0.0))
      throw InputError(fmt::format("--stress kernel: --kernel-width {}: must be > 0", o.kernel_width));
    if (!slabs_1d) throw InputError("--stress kernel: slab bins (--axis x, y or z) without --grid or --z-range only");
  }
  const bool polar = o.flow_axis == 3;  // azimuthal flow in shells (the circular cell)
  if (polar && !(bins.axis == Axis::r && (bins.n2 == 0 || bins.restrict_only)))
    throw InputError("--flow theta: shells (--axis r, optionally with --z-range) only");
  if (o.balance || (o.flow_axis >= 0 && !polar)) {
    const char* what = o.balance ? "--check-balance" : "--flow";
    if (!slab_layers) throw InputError(fmt::format("{}: slab bins (--axis x, y or z), without --grid, only", what));
  }
  if (o.flow_axis >= 0 && !polar) {
    if (o.flow_axis > 2) throw InputError(fmt::format("--flow {}: allowed: x, y, z, theta", o.flow_axis));
    if (o.flow_axis == static_cast<int>(bins.axis))
      throw InputError(fmt::format("--flow {}: the flow direction must differ from the binned axis {}",
                                   "xyz"[o.flow_axis], "xyz"[static_cast<int>(bins.axis)]));
  }
  const std::size_t S = d.species_names.size();
  std::vector<const Frame*> frames;
  for (const Frame& f : d.frames) {
    if (f.time >= o.t_from && (o.t_to_exclusive ? f.time < o.t_to : f.time <= o.t_to)) frames.push_back(&f);
  }
  if (frames.empty())
    throw InputError(fmt::format("{}: no frame with {} <= time <= {} (the file has {} frames from {} to {})", d.source,
                                 o.t_from, o.t_to, d.frames.size(), d.frames.front().time, d.frames.back().time));
  std::vector<std::vector<Acc>> acc(S, std::vector<Acc>(nb));
  std::vector<std::vector<Sym6>> sig_c(S + 1, std::vector<Sym6>(nb, Sym6{}));
  // Per unordered pair of kinds (S species and the wall partner, index S): min (S + 1) + max.
  const std::size_t kinds = S + 1;
  std::vector<std::vector<Sym6>> sig_pair(kinds * kinds, std::vector<Sym6>(nb, Sym6{}));
  std::vector<double> z_sum(nb, 0.0), dia_sum(nb, 0.0), dia_vol(nb, 0.0);
  // Momentum balance: Σ_frames Σ_j V_j v_a v_b per bin (the whole momentum flux, before any
  // split), and Σ_j V_j v of the first and the last frame (the time derivative).
  std::vector<Sym6> flux_sum(nb, Sym6{});
  std::vector<std::array<double, 3>> momentum_first(nb), momentum_last(nb);
  std::vector<int> z_frames(nb, 0);
  std::vector<bool> present(S, false);
  if (o.all_species) {
    for (const Frame& f : d.frames)
      for (std::size_t i = 0; i < f.size(); ++i)
        if (o.include_fixed || f.motion[i] < 0) present[static_cast<std::size_t>(f.species[i])] = true;
  }
  Profiles p;
  p.frames = static_cast<int>(frames.size());
  p.have_contacts = true;
  for (const Frame* f : frames) p.have_contacts = p.have_contacts && f->has_contacts;

  std::vector<Entry> entries;
  std::vector<std::pair<int, double>> parts;
  std::vector<Vec3> vel;  // each particle's velocity in the bins' frame at its centre
  std::vector<double> W(S * nb), Wall(nb), Zs(nb);
  std::vector<std::array<double, 3>> M(S * nb);
  std::vector<Sym6> C(S * nb);
  for (const Frame* fp : frames) {
    const Frame& f = *fp;
    auto counted = [&](std::size_t i) { return o.include_fixed || f.motion[i] < 0; };
    entries.clear();
    vel.resize(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (!counted(i)) continue;
      present[static_cast<std::size_t>(f.species[i])] = true;
      vel[i] = bins.basis_at(f.pos[i])(f.vel[i]);  // (u, v, w): Cartesian, or (u_θ, u_r, u_z)
      parts.clear();
      bins.sphere(f.pos[i], f.radius[i], parts);
      for (const auto& [k, v] : parts) entries.push_back({i, k, v});
    }
    // Pass 1: Σ V and Σ V u per species and bin → snapshot means [3.17] (in the bins' frame, so
    // that shells average each particle's own u_θ, u_r, not the Cartesian components).
    std::fill(W.begin(), W.end(), 0.0);
    std::fill(M.begin(), M.end(), std::array<double, 3>{});
    std::fill(C.begin(), C.end(), Sym6{});
    for (const Entry& e : entries) {
      const std::size_t s = static_cast<std::size_t>(f.species[e.particle]) * nb + static_cast<std::size_t>(e.bin);
      W[s] += e.vol;
      dia_sum[static_cast<std::size_t>(e.bin)] += e.vol * 2.0 * f.radius[e.particle];
      dia_vol[static_cast<std::size_t>(e.bin)] += e.vol;
      for (int a = 0; a < 3; ++a) M[s][static_cast<std::size_t>(a)] += e.vol * vel[e.particle][a];
    }
    for (std::size_t s = 0; s < S * nb; ++s) {
      if (W[s] > 0.0) {
        for (double& m : M[s]) m /= W[s];
      }
    }
    // Pass 2: fluctuations about the same snapshot's bin mean [3.18] (shells: about the polar mean,
    // so that a rigid rotation has none).
    for (const Entry& e : entries) {
      const std::size_t s = static_cast<std::size_t>(f.species[e.particle]) * nb + static_cast<std::size_t>(e.bin);
      const Vec3& v = vel[e.particle];
      const double du = v.x - M[s][0], dv = v.y - M[s][1], dw = v.z - M[s][2];
      const Sym6 q{du * du, dv * dv, dw * dw, du * dv, du * dw, dv * dw};
      for (std::size_t c = 0; c < 6; ++c) C[s][c] += e.vol * q[c];
    }
    if (o.balance) {
      // Σ_j V v_a v_b = W M_a M_b + Σ_j V (v − M)_a (v − M)_b per species, exactly.
      const bool first = fp == frames.front();
      for (std::size_t k = 0; k < nb; ++k) {
        std::array<double, 3>& mom = momentum_last[k];
        mom = {};
        for (std::size_t sp = 0; sp < S; ++sp) {
          const std::size_t s = sp * nb + k;
          if (!(W[s] > 0.0)) continue;
          const std::array<double, 3>& m = M[s];
          const Sym6 mm{m[0] * m[0], m[1] * m[1], m[2] * m[2], m[0] * m[1], m[0] * m[2], m[1] * m[2]};
          for (std::size_t c = 0; c < 6; ++c) flux_sum[k][c] += W[s] * mm[c] + C[s][c];
          for (std::size_t c = 0; c < 3; ++c) mom[c] += W[s] * m[c];
        }
        if (first) momentum_first[k] = mom;
      }
    }
    for (std::size_t sp = 0; sp < S; ++sp) {
      for (std::size_t k = 0; k < nb; ++k) {
        const std::size_t s = sp * nb + k;
        if (!(W[s] > 0.0)) continue;
        Acc& a = acc[sp][k];
        a.vol += W[s];
        ++a.frames;
        for (std::size_t c = 0; c < 3; ++c) a.mean[c] += M[s][c];
        for (std::size_t c = 0; c < 6; ++c) a.corr[c] += C[s][c] / W[s];
      }
    }
    if (!f.has_contacts) continue;
    ++p.contact_frames;
    std::unordered_map<std::int64_t, std::size_t> index;
    index.reserve(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) index[f.id[i]] = i;
    std::vector<int> ncontacts(f.size(), 0);
    for (const Contact& c : f.contacts) {
      const auto ii = index.find(c.id_i);
      if (ii == index.end())
        throw InputError(fmt::format("{}: frame at time {}: contact names particle {}, which is not in the frame",
                                     d.source, f.time, c.id_i));
      const std::size_t i = ii->second;
      ++ncontacts[i];
      long j = -1;
      if (c.id_j >= 0) {
        const auto jj = index.find(c.id_j);
        if (jj == index.end())
          throw InputError(fmt::format("{}: frame at time {}: contact names particle {}, which is not in the frame",
                                       d.source, f.time, c.id_j));
        j = static_cast<long>(jj->second);
        ++ncontacts[jj->second];
      }
      // −F ⊗ l [6.23]; the symmetric part, compressive positive; in the bins' frame at the contact
      // point (shells: F and l in (e_θ, e_r, ẑ) there, so that t is σ_θθ σ_rr σ_zz σ_θr σ_θz σ_rz).
      const Basis basis = bins.basis_at(c.point);
      const Vec3 F = basis(c.force), l = basis(c.branch);
      const Sym6 t{-F.x * l.x,
                   -F.y * l.y,
                   -F.z * l.z,
                   -0.5 * (F.x * l.y + F.y * l.x),
                   -0.5 * (F.x * l.z + F.z * l.x),
                   -0.5 * (F.y * l.z + F.z * l.y)};
      parts.clear();
      if (o.method == StressMethod::branch) {
        bins.segment(f.pos[i], c.branch, parts);
      } else if (o.method == StressMethod::kernel) {
        kernel_parts(bins, f.pos[i], c.branch, o.kernel_width, parts);
      } else {
        const int k = bins.locate(c.point);
        if (k >= 0) parts.emplace_back(k, 1.0);
      }
      // Species split [6.24, 6.25]: like pairs to their species, unlike pairs half to each; a
      // contact with a wall or a prescribed particle counts wholly for the counted partner.
      const int si = counted(i) ? f.species[i] : -1;
      const int sj = j >= 0 && counted(static_cast<std::size_t>(j)) ? f.species[static_cast<std::size_t>(j)] : -1;
      const std::size_t ki = si >= 0 ? static_cast<std::size_t>(si) : S,
                        kj = sj >= 0 ? static_cast<std::size_t>(sj) : S;
      std::vector<Sym6>& pair = sig_pair[std::min(ki, kj) * kinds + std::max(ki, kj)];
      for (const auto& [k, w] : parts) {
        const auto kb = static_cast<std::size_t>(k);
        for (std::size_t c6 = 0; c6 < 6; ++c6) {
          sig_c[S][kb][c6] += w * t[c6];
          pair[kb][c6] += w * t[c6];
          if (si >= 0 && sj >= 0 && si != sj) {
            sig_c[static_cast<std::size_t>(si)][kb][c6] += 0.5 * w * t[c6];
            sig_c[static_cast<std::size_t>(sj)][kb][c6] += 0.5 * w * t[c6];
          } else if (si >= 0 || sj >= 0) {
            sig_c[static_cast<std::size_t>(si >= 0 ? si : sj)][kb][c6] += w * t[c6];
          }
        }
      }
    }
    // Coordination number: volume-weighted mean contact count of the counted particles.
    std::fill(Wall.begin(), Wall.end(), 0.0);
    std::fill(Zs.begin(), Zs.end(), 0.0);
    for (const Entry& e : entries) {
      Wall[static_cast<std::size_t>(e.bin)] += e.vol;
      Zs[static_cast<std::size_t>(e.bin)] += e.vol * ncontacts[e.particle];
    }
    for (std::size_t k = 0; k < nb; ++k) {
      if (Wall[k] > 0.0) {
        z_sum[k] += Zs[k] / Wall[k];
        ++z_frames[k];
      }
    }
  }

  // Time averages and the mixture [3.16]–[3.22].
  p.lo.resize(nb);
  p.hi.resize(nb);
  p.center.resize(nb);
  const int n2 = std::max(bins.n2, 1);
  for (std::size_t k = 0; k < nb; ++k) {
    const int k1 = static_cast<int>(k) / n2;
    p.lo[k] = bins.edge(k1);
    p.hi[k] = bins.edge(k1 + 1);
    p.center[k] = bins.center(k1);
  }
  p.grid = bins.n2 > 0 && !bins.restrict_only;
  if (p.grid) {
    p.axis1_name = std::string(1, "xyzr"[static_cast<int>(bins.axis)]);
    p.axis2_name = std::string(1, "xyzr"[static_cast<int>(bins.axis2)]);
    for (std::size_t k = 0; k < nb; ++k) {
      const int k2 = static_cast<int>(k) % n2;
      p.lo2.push_back(bins.edge2(k2));
      p.hi2.push_back(bins.edge2(k2 + 1));
      p.center2.push_back(bins.center2(k2));
    }
  }
  init(p.mix, "mix", nb);
  std::vector<std::size_t> which;
  for (std::size_t s = 0; s < S; ++s) {
    if (!present[s]) continue;
    which.push_back(s);
    p.species.emplace_back();
    init(p.species.back(), d.species_names[s], nb);
  }
  const double N = static_cast<double>(frames.size());
  for (std::size_t k = 0; k < nb; ++k) {
    const double vbin = bins.volume(static_cast<int>(k));
    double fmix = 0.0;
    std::array<double, 3> vm{};
    Sym6 cm{};
    for (std::size_t q = 0; q < which.size(); ++q) {
      const Acc& a = acc[which[q]][k];
      SpeciesProfile& sp = p.species[q];
      sp.f[k] = a.vol / (N * vbin);  // [3.16]
      if (a.frames == 0) continue;
      for (std::size_t c = 0; c < 3; ++c) sp.vel[k][c] = a.mean[c] / a.frames;   // [3.17]
      for (std::size_t c = 0; c < 6; ++c) sp.corr[k][c] = a.corr[c] / a.frames;  // [3.18]
      sp.T[k] = (sp.corr[k][0] + sp.corr[k][1] + sp.corr[k][2]) / 3.0;           // [3.19]
      fmix += sp.f[k];
      for (std::size_t c = 0; c < 3; ++c) vm[c] += sp.f[k] * sp.vel[k][c];
      for (std::size_t c = 0; c < 6; ++c) cm[c] += sp.f[k] * sp.corr[k][c];
    }
    p.mix.f[k] = fmix;  // [3.20]
    if (fmix > 0.0) {
      for (std::size_t c = 0; c < 3; ++c) p.mix.vel[k][c] = vm[c] / fmix;  // [3.21]
      for (std::size_t c = 0; c < 6; ++c) p.mix.corr[k][c] = cm[c] / fmix;
      p.mix.T[k] = (p.mix.corr[k][0] + p.mix.corr[k][1] + p.mix.corr[k][2]) / 3.0;
      p.mix.phi[k] = 1.0;
      for (std::size_t c = 0; c < 6; ++c) p.mix.sigma_k[k][c] = o.density * fmix * p.mix.corr[k][c];
    }
    if (p.have_contacts) {
      const double nc = static_cast<double>(p.contact_frames);
      for (std::size_t c = 0; c < 6; ++c) p.mix.sigma_c[k][c] = sig_c[S][k][c] / (nc * vbin);  // [6.23]
      p.Z.push_back(z_frames[k] > 0 ? z_sum[k] / z_frames[k] : kNaN);
    }
    for (std::size_t q = 0; q < which.size(); ++q) {
      SpeciesProfile& sp = p.species[q];
      if (p.have_contacts) {
        const double nc = static_cast<double>(p.contact_frames);
        for (std::size_t c = 0; c < 6; ++c) sp.sigma_c[k][c] = sig_c[which[q]][k][c] / (nc * vbin);  // [6.24, 6.25]
      }
      if (fmix > 0.0) sp.phi[k] = sp.f[k] / fmix;
      if (acc[which[q]][k].frames == 0) continue;
      for (std::size_t c = 0; c < 3; ++c) sp.flux[k][c] = sp.f[k] * (sp.vel[k][c] - p.mix.vel[k][c]);  // [3.22]
      for (std::size_t c = 0; c < 6; ++c) sp.sigma_k[k][c] = o.density * sp.f[k] * sp.corr[k][c];
      // Partition coefficients (SPEC §3.2): ψ = σ_i/σ, R = ψ/φ, yy components.
      sp.psi_k[k] = sp.sigma_k[k][1] / p.mix.sigma_k[k][1];
      sp.R_k[k] = sp.psi_k[k] / sp.phi[k];
      if (p.have_contacts) {
        sp.psi_c[k] = sp.sigma_c[k][1] / p.mix.sigma_c[k][1];
        sp.R_c[k] = sp.psi_c[k] / sp.phi[k];
      }
    }
    p.d_mean.push_back(dia_vol[k] > 0.0 ? dia_sum[k] / dia_vol[k] : kNaN);
  }
  if (p.have_contacts) {
    // Pair-type split (Fig 6.6a): the listed species and the wall partner, pairs in list order.
    std::vector<std::size_t> kind = which;
    kind.push_back(S);
    auto name = [&](std::size_t q) { return q == S ? std::string(kWallPartner) : d.species_names[q]; };
    const double nc = static_cast<double>(p.contact_frames);
    // The stress of the contacts between kinds a and b (species indices, or S for the wall).
    auto pair_stress = [&](std::size_t a, std::size_t b, std::string pair_name) {
      PairStress ps{std::move(pair_name), std::vector<Sym6>(nb)};
      const std::vector<Sym6>& sum = sig_pair[std::min(a, b) * kinds + std::max(a, b)];
      for (std::size_t k = 0; k < nb; ++k) {
        const double vbin = bins.volume(static_cast<int>(k));
        for (std::size_t c = 0; c < 6; ++c) ps.sigma_c[k][c] = sum[k][c] / (nc * vbin);
      }
      return ps;
    };
    for (std::size_t a = 0; a < kind.size(); ++a) {
      for (std::size_t b = a; b < kind.size(); ++b) {
        p.pair_sigma_c.push_back(pair_stress(kind[a], kind[b], name(kind[a]) + "_" + name(kind[b])));
      }
    }
    if (which.size() == 2) {
      if (const auto sl = small_and_large(d, o, {which[0], which[1]})) {
        const std::size_t small = (*sl)[0], large = (*sl)[1];
        p.size_pair_sigma_c.push_back(pair_stress(small, small, "ss"));
        p.size_pair_sigma_c.push_back(pair_stress(small, large, "sl"));
        p.size_pair_sigma_c.push_back(pair_stress(large, large, "ll"));
      }
    }
  }
  if (o.flow_axis >= 0 || o.balance) {
    if (!p.have_contacts)
      throw InputError(fmt::format("{}: {} needs the contact stress, and not every frame has contacts", d.source,
                                   o.flow_axis >= 0 ? "--flow" : "--check-balance"));
  }
  const int ax = static_cast<int>(bins.axis);
  auto total = [&](std::size_t k, int a, int b) {  // (σ^c + σ^k)_ab of the mixture, in the bins' frame
    static constexpr int idx[3][3] = {{0, 3, 4}, {3, 1, 5}, {4, 5, 2}};
    const auto c = static_cast<std::size_t>(idx[a][b]);
    return p.mix.sigma_c[k][c] + (std::isnan(p.mix.sigma_k[k][c]) ? 0.0 : p.mix.sigma_k[k][c]);
  };
  if (bins.polar()) {
    // The mixture's polar means ū_θ = u_mix, ū_r = v_mix under their polar names as well.
    std::vector<double> ur(nb), ut(nb);
    for (std::size_t k = 0; k < nb; ++k) {
      ut[k] = p.mix.vel[k][0];
      ur[k] = p.mix.vel[k][1];
    }
    p.extra.emplace_back("u_r", ur);
    p.extra.emplace_back("u_theta", ut);
  }
  if (o.flow_axis >= 0) {
    // Rheology [1.1, 1.3]: γ̇ = |dū_f/da| (central differences; the circular cell, SPEC §3.3:
    // |dū_θ/dr − ū_θ/r| at the shell centre), P = tr(σ^c + σ^k)/3, τ = (σ^c + σ^k)_af, μ = |τ|/P,
    // I = γ̇ d̄ / sqrt(P/ρ_m). Shells: f = θ is component u (index 0), a = r is v (index 1).
    const int fc = polar ? 0 : o.flow_axis, ac = polar ? 1 : ax;
    std::vector<double> u(nb), P(nb), tau(nb), mu(nb), I(nb);
    for (std::size_t k = 0; k < nb; ++k) u[k] = p.mix.vel[k][static_cast<std::size_t>(fc)];
    std::vector<double> gd = gradient(u, p.center);
    for (std::size_t k = 0; k < nb; ++k) {
      gd[k] = std::fabs(polar ? gd[k] - u[k] / p.center[k] : gd[k]);
      P[k] = (total(k, 0, 0) + total(k, 1, 1) + total(k, 2, 2)) / 3.0;
      tau[k] = total(k, ac, fc);
      mu[k] = P[k] > 0.0 ? std::fabs(tau[k]) / P[k] : kNaN;
      I[k] = P[k] > 0.0 ? gd[k] * p.d_mean[k] / std::sqrt(P[k] / o.density) : kNaN;
    }
    p.extra.emplace_back("shear_rate", gd);
    p.extra.emplace_back("pressure", P);
    p.extra.emplace_back("tau", tau);
    p.extra.emplace_back("mu", mu);
    p.extra.emplace_back("I", I);
    p.extra.emplace_back("d_mean", p.d_mean);
  }
  if (o.balance) {
    // Momentum balance: d(σ^c + σ^k)_ab/da along the binned axis a, b = x, y, z.
    for (int b = 0; b < 3; ++b) {
      std::vector<double> q(nb);
      for (std::size_t k = 0; k < nb; ++k) q[k] = total(k, ax, b);
      p.extra.emplace_back(fmt::format("dsigma_{}{}_d{}", "xyz"[ax], "xyz"[b], "xyz"[ax]), gradient(q, p.center));
    }
    const double span = frames.back()->time - frames.front()->time;
    add_momentum_balance(p, bins, o, flux_sum, momentum_first, momentum_last, static_cast<double>(frames.size()), span);
  }
  return p;
}

}  // namespace demix::analysis
