#include "simulate/fluid/outlet_boundary.h"

#include <algorithm>

#include "common/h5_rows.h"

namespace fbmr::fluid {

OutletBoundary::OutletBoundary(const GasFaces& faces, const OutletSettings& settings)
    : top_(faces.top()),
      cellsPerLayer_(faces.grid().cellsPerLayer()),
      settings_(settings),
      c2_(settings.soundSpeed_m_s * settings.soundSpeed_m_s) {
  const std::size_t n = top_.size();
  density_.assign(n, settings_.pressure_pa / c2_);
  for (auto* v : {&ux_, &uy_, &w_, &transverse_.mass, &transverse_.mx, &transverse_.my, &transverse_.mz})
    v->assign(n, 0.0);
  for (auto& h : rates_)
    for (auto& f : h) f.assign(n, 0.0);
}

void OutletBoundary::setFromCells(std::span<const double> pressure, std::span<const double> ux,
                                  std::span<const double> uy, std::span<const double> uz) {
  const auto& top = top_;
  const std::size_t perLayer = cellsPerLayer_;
  for (std::size_t t = 0; t < top.size(); ++t) {
    const std::size_t c = top[t].cell;
    density_[t] = (1.5 * pressure[c] - 0.5 * pressure[c - perLayer]) / c2_;  // p at z = H, linearly
    ux_[t] = ux[c];
    uy_[t] = uy[c];
    w_[t] = uz[c];
  }
}

void OutletBoundary::toOutletPressure() noexcept {
  for (double& rho : density_) rho = settings_.pressure_pa / c2_;
}

void OutletBoundary::followCells(std::span<const double> ux, std::span<const double> uy, std::span<const double> uz) {
  if (settings_.kind != OutletKind::fixedPressure) return;
  const auto& top = top_;
  for (std::size_t t = 0; t < top.size(); ++t) {
    const std::size_t c = top[t].cell;
    density_[t] = settings_.pressure_pa / c2_;
    ux_[t] = ux[c];
    uy_[t] = uy[c];
    w_[t] = uz[c];
  }
}

void OutletBoundary::computeRates(const OutletCells& cells) {
  auto& [dRho, dUx, dUy, dW] = rates_[0];
  if (settings_.kind == OutletKind::fixedPressure) {
    for (auto* v : {&dRho, &dUx, &dUy, &dW}) std::fill(v->begin(), v->end(), 0.0);
    return;
  }
  const auto& top = top_;
  const double c = settings_.soundSpeed_m_s, c2 = c2_, g = settings_.gravity_m_s2;
  const Transverse& lat = transverse_;
  for (std::size_t t = 0; t < top.size(); ++t) {
    const std::size_t cell = top[t].cell;
    const double h = top[t].halfThickness_m;
    const double rho = density_[t], w = w_[t], pb = c2 * rho;
    // One-sided derivatives from the interior (docs/physics.md 8.1).
    const double dpdz = (pb - cells.pressure_pa[cell]) / h, dwdz = (w - cells.uz_m_s[cell]) / h;
    const double lPlus = (w + c) * (dpdz + rho * c * dwdz);
    const double mach = w / c;
    const double k = settings_.relaxation * (1.0 - mach * mach) * c / settings_.height_m;
    const double lMinus = k * (pb - settings_.pressure_pa) + rho * c * g;
    const double alpha = cells.alpha_kg_m3[cell];
    const double dRhoT = lat.mass[t] / cells.voidage[cell];
    const double dUxT = (lat.mx[t] - cells.ux_m_s[cell] * lat.mass[t]) / alpha;
    const double dUyT = (lat.my[t] - cells.uy_m_s[cell] * lat.mass[t]) / alpha;
    const double dWT = (lat.mz[t] - cells.uz_m_s[cell] * lat.mass[t]) / alpha;
    dRho[t] = -(lPlus + lMinus) / (2.0 * c2) + dRhoT;
    dW[t] = -(lPlus - lMinus) / (2.0 * rho * c) + dWT - g;
    const double lx = w > 0.0 ? w * (ux_[t] - cells.ux_m_s[cell]) / h : k * ux_[t];
    const double ly = w > 0.0 ? w * (uy_[t] - cells.uy_m_s[cell]) / h : k * uy_[t];
    dUx[t] = -lx + dUxT;
    dUy[t] = -ly + dUyT;
  }
}

void OutletBoundary::advance(const Ab3Coefficients& ab3, double h) {
  if (settings_.kind == OutletKind::characteristic) {
    std::array<std::vector<double>*, c_fields> y{&density_, &ux_, &uy_, &w_};
    for (int q = 0; q < c_fields; ++q) {
      const auto &f0 = rates_[0][q], &f1 = rates_[1][q], &f2 = rates_[2][q];
      std::vector<double>& v = *y[q];
      for (std::size_t t = 0; t < v.size(); ++t) v[t] += ab3Increment(ab3, h, f0[t], f1[t], f2[t]);
    }
  }
  std::swap(rates_[2], rates_[1]);
  std::swap(rates_[1], rates_[0]);
}

void OutletBoundary::save(hid_t g) const {
  const std::size_t n = size();
  h5::writeDoubles(g, "density", {n}, density_.data(), "kg/m^3");
  h5::writeRows3(g, "velocity", ux_, uy_, w_, "m/s");
  const char* const densityRate[2] = {"density_rate1", "density_rate2"};
  const char* const velocityRate[2] = {"velocity_rate1", "velocity_rate2"};
  for (int h = 1; h <= 2; ++h) {
    const auto& r = rates_[h];
    h5::writeDoubles(g, densityRate[h - 1], {n}, r[0].data(), "kg/(m^3 s)");
    h5::writeRows3(g, velocityRate[h - 1], r[1], r[2], r[3], "m/s^2");
  }
  h5::writeIndexScale(g, "top_face", n);
  h5::writeComponentScale(g);
  for (const char* name : {"density", densityRate[0], densityRate[1]}) h5::attachDimensionScales(g, name, {"top_face"});
  for (const char* name : {"velocity", velocityRate[0], velocityRate[1]})
    h5::attachDimensionScales(g, name, {"top_face", "component"});
}

void OutletBoundary::restore(hid_t g, const std::string& file) {
  const std::size_t n = size();
  density_ = h5::readRows(g, "density", n, file);
  h5::readRows3(g, "velocity", n, file, ux_, uy_, w_);
  const char* const densityRate[2] = {"density_rate1", "density_rate2"};
  const char* const velocityRate[2] = {"velocity_rate1", "velocity_rate2"};
  for (int h = 1; h <= 2; ++h) {
    auto& r = rates_[h];
    r[0] = h5::readRows(g, densityRate[h - 1], n, file);
    h5::readRows3(g, velocityRate[h - 1], n, file, r[1], r[2], r[3]);
  }
}

}  // namespace fbmr::fluid
