#include "demix/contact/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace demix {

double contact_duration_estimate(ContactLaw law, double kn, double m_eff, double v) {
  if (law == ContactLaw::linear_spring_dashpot) return std::numbers::pi * std::sqrt(m_eff / kn);
  return 3.21 * std::pow(m_eff / kn, 0.4) * std::pow(v, -0.2);
}

double shortest_contact(const ContactModel& model, double v) {
  double t = std::numeric_limits<double>::infinity();
  for (int a = 0; a < model.n_species(); ++a) {
    for (int b = 0; b < model.n_species(); ++b) {
      const PairEntry& e = model.pair_entry(a, b);
      t = std::min(t, contact_duration_estimate(model.law, e.kn, e.m_eff, v));
    }
    for (int m : model.wall_materials) {
      const PairEntry& e = model.wall_entry(a, m);
      t = std::min(t, contact_duration_estimate(model.law, e.kn, e.m_eff, v));
    }
  }
  return t;
}

}  // namespace demix
