#include "simulate/fluid/gas_state.h"

#include "common/errors.h"
#include "common/h5_rows.h"

namespace fbmr::fluid {
namespace {

const char* const c_rateNames[2][2] = {{"eps_rho_rate1", "momentum_rate1"}, {"eps_rho_rate2", "momentum_rate2"}};
const char* const c_netInflowNames[3] = {"net_inflow_kg_s", "net_inflow1_kg_s", "net_inflow2_kg_s"};

}  // namespace

void GasState::resize(std::size_t cells) {
  for (auto* v : {&alpha, &mx, &my, &mz}) v->assign(cells, 0.0);
  eps.assign(cells, 1.0);
  for (auto& h : rates)
    for (auto& f : h) f.assign(cells, 0.0);
}

void GasState::save(hid_t g) const {
  const std::size_t n = cellCount();
  h5::writeDoubles(g, "eps_rho", {n}, alpha.data(), "kg/m^3");
  h5::writeRows3(g, "momentum", mx, my, mz, "kg/(m^2 s)");
  h5::writeDoubles(g, "voidage", {n}, eps.data(), "1");
  for (int h = 1; h <= 2; ++h) {
    const auto& r = rates[h];
    h5::writeDoubles(g, c_rateNames[h - 1][0], {n}, r[0].data(), "kg/(m^3 s)");
    h5::writeRows3(g, c_rateNames[h - 1][1], r[1], r[2], r[3], "kg/(m^2 s^2)");
  }
  h5::writeAttribute(g, "history_depth", static_cast<std::int64_t>(historyDepth));
  h5::writeAttribute(g, "steps", static_cast<std::int64_t>(steps));
  for (int k = 0; k < 3; ++k) h5::writeAttribute(g, c_netInflowNames[k], netInflowHistory_kg_s[k]);
  h5::writeAttribute(g, "initial_mass_kg", initialMass_kg);
  h5::writeAttribute(g, "integrated_inflow_kg", integratedInflow_kg);
  h5::writeIndexScale(g, "cell", n);
  h5::writeComponentScale(g);
  for (const char* name : {"eps_rho", "voidage", c_rateNames[0][0], c_rateNames[1][0]})
    h5::attachDimensionScales(g, name, {"cell"});
  for (const char* name : {"momentum", c_rateNames[0][1], c_rateNames[1][1]})
    h5::attachDimensionScales(g, name, {"cell", "component"});
}

void GasState::restore(hid_t g, const std::string& file) {
  const std::size_t n = cellCount();
  alpha = h5::readRows(g, "eps_rho", n, file);
  h5::readRows3(g, "momentum", n, file, mx, my, mz);
  eps = h5::readRows(g, "voidage", n, file);
  for (int h = 1; h <= 2; ++h) {
    auto& r = rates[h];
    r[0] = h5::readRows(g, c_rateNames[h - 1][0], n, file);
    h5::readRows3(g, c_rateNames[h - 1][1], n, file, r[1], r[2], r[3]);
  }
  const std::int64_t depth = h5::readIntAttribute(g, "history_depth", file);
  if (depth < 0 || depth > 2)
    throw IoError(file + ": gas history_depth = " + std::to_string(depth) + " is not in 0..2");
  historyDepth = static_cast<int>(depth);
  steps = static_cast<std::uint64_t>(h5::readIntAttribute(g, "steps", file));
  for (int k = 0; k < 3; ++k) netInflowHistory_kg_s[k] = h5::readDoubleAttribute(g, c_netInflowNames[k], file);
  initialMass_kg = h5::readDoubleAttribute(g, "initial_mass_kg", file);
  integratedInflow_kg = h5::readDoubleAttribute(g, "integrated_inflow_kg", file);
}

}  // namespace fbmr::fluid
