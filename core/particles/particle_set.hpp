#pragma once
// Structure-of-arrays particle storage: one flat array per field, so a pair loop
// streams only what it reads, and a halo exchange or a device copy can move fields
// as plain buffers. Fluid and walls are separate ParticleSets (a boundary model acts
// on the (fluid, walls) pair instead of branching inside every force).
#include <array>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

namespace sph {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

template <int D>
using VecArray = std::vector<Vec<D>>;

template <int D>
using Mat = Eigen::Matrix<double, D, D>;

// The first D coordinates of a scene point (scenes store points as 3 numbers, m).
template <int D>
Vec<D> point_of(const std::array<double, 3>& a) {
  return Eigen::Map<const Vec<D>>(a.data());
}

// A vector array as D consecutive doubles per element, for loops that index it flat;
// nullptr when empty (a.data()->data() would reach through a null pointer).
template <int D>
const double* flat_data(const VecArray<D>& a) {
  return a.empty() ? nullptr : a.front().data();
}

template <int D>
struct ParticleSet {
  // State (SI units).
  VecArray<D> r;                  // position, m
  VecArray<D> v;                  // velocity, m/s
  std::vector<double> rho;        // density, kg/m^3
  std::vector<double> p;          // pressure, Pa (from the equation of state)
  std::vector<double> c;          // sound speed, m/s (from the equation of state)
  std::vector<double> p_rho2;     // p / rho^2, Pa m^6/kg^2: once per particle, not per pair
  std::vector<double> m;          // mass, kg
  std::vector<std::uint32_t> id;  // stable particle id (survives reordering)

  // Time derivatives, written by the right-hand side.
  VecArray<D> dvdt;            // acceleration, m/s^2
  VecArray<D> drdt;            // transport velocity (v + XSPH), m/s; empty without transport_velocity
  std::vector<double> drhodt;  // density rate, kg/m^3/s

  // False where dr/dt is v itself (no XSPH, and for walls): drdt stays empty and the
  // integrators move particles with v (a scene pays only for what it uses: 16 bytes
  // per particle in 2D, 24 in 3D). Set with use_transport_velocity.
  bool transport_velocity = true;

  // Extra per-particle scalars a plugin asks for at setup (a scene pays only for the
  // plugins it uses). Reordering permutes them with the rest.
  std::vector<std::string> extra_names;
  std::vector<std::vector<double>> extra;

  std::size_t size() const { return r.size(); }

  void use_transport_velocity(bool on) {
    transport_velocity = on;
    if (on)
      drdt.resize(size(), Vec<D>::Zero());
    else
      VecArray<D>().swap(drdt);
  }
  // dr/dt of every particle as an array: drdt, or v itself (an integrator reads it before
  // it moves v on, so it is v as the rates were evaluated).
  const Vec<D>* transport_rates() const { return transport_velocity ? drdt.data() : v.data(); }
  // dr/dt of particle i (outside per-pair loops: they dispatch on transport_velocity once).
  const Vec<D>& transport(std::size_t i) const { return transport_rates()[i]; }

  void resize(std::size_t n) {
    r.resize(n, Vec<D>::Zero());
    v.resize(n, Vec<D>::Zero());
    rho.resize(n, 0.0);
    p.resize(n, 0.0);
    c.resize(n, 0.0);
    p_rho2.resize(n, 0.0);
    m.resize(n, 0.0);
    id.resize(n, 0);
    dvdt.resize(n, Vec<D>::Zero());
    if (transport_velocity) drdt.resize(n, Vec<D>::Zero());
    drhodt.resize(n, 0.0);
    for (auto& e : extra) e.resize(n, 0.0);
  }

  // Copies every field of particle `from` onto particle `to` (halo copies).
  void copy_particle(std::size_t to, std::size_t from) {
    r[to] = r[from];
    v[to] = v[from];
    rho[to] = rho[from];
    p[to] = p[from];
    c[to] = c[from];
    p_rho2[to] = p_rho2[from];
    m[to] = m[from];
    id[to] = id[from];
    dvdt[to] = dvdt[from];
    if (transport_velocity) drdt[to] = drdt[from];
    drhodt[to] = drhodt[from];
    for (auto& e : extra) e[to] = e[from];
  }

  // Index of a plugin's extra scalar field, created (zeroed) on first request.
  std::size_t add_scalar(const std::string& name) {
    for (std::size_t i = 0; i < extra_names.size(); ++i)
      if (extra_names[i] == name) return i;
    extra_names.push_back(name);
    extra.emplace_back(size(), 0.0);
    return extra.size() - 1;
  }

  // new[i] = old[order[i]] for every field; `order` may be shorter than size(): the
  // particles it leaves out are dropped.
  void gather(const std::vector<std::uint32_t>& order) {
    gather_field(r, order);
    gather_field(v, order);
    gather_field(rho, order);
    gather_field(p, order);
    gather_field(c, order);
    gather_field(p_rho2, order);
    gather_field(m, order);
    gather_field(id, order);
    gather_field(dvdt, order);
    if (transport_velocity) gather_field(drdt, order);
    gather_field(drhodt, order);
    for (auto& e : extra) gather_field(e, order);
    // The scratch is released, not kept: sorts come only with the (infrequent) list
    // rebuilds, and three idle arrays would cost 28 bytes per particle in 2D.
    std::vector<double>().swap(scratch_real_);
    std::vector<std::uint32_t>().swap(scratch_id_);
    VecArray<D>().swap(scratch_vec_);
  }

  // Bytes held per particle (capacity, all fields): written in docs/performance.md.
  std::size_t bytes_per_particle() const {
    const std::size_t vec = (transport_velocity ? 4 : 3) * sizeof(Vec<D>);
    const std::size_t scal = 7 * sizeof(double) + sizeof(std::uint32_t) + extra.size() * sizeof(double);
    return vec + scal;
  }

 private:
  // Gathers into a scratch buffer of the same type and swaps: the old storage becomes
  // the scratch for the next field of that type, one allocation per type and sort.
  template <class T>
  void gather_field(std::vector<T>& f, const std::vector<std::uint32_t>& order) {
    std::vector<T>& tmp = scratch<T>();
    tmp.resize(order.size());
    const auto n = static_cast<long>(order.size());
#pragma omp parallel for schedule(static) if (n > 20000)
    for (long i = 0; i < n; ++i) tmp[i] = f[order[i]];
    f.swap(tmp);
  }
  template <class T>
  std::vector<T>& scratch() {
    if constexpr (std::is_same_v<T, double>)
      return scratch_real_;
    else if constexpr (std::is_same_v<T, std::uint32_t>)
      return scratch_id_;
    else
      return scratch_vec_;
  }
  std::vector<double> scratch_real_;
  std::vector<std::uint32_t> scratch_id_;
  VecArray<D> scratch_vec_;
};

}  // namespace sph
