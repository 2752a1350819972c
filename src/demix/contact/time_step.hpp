#pragma once
// How well a time step resolves the contacts of a contact model.
#include "demix/contact/contact_model.hpp"

namespace demix {

/// Duration of an undamped normal collision at impact speed v:
///   Hertz  t_c = 3.21 (m_eff/k_n)^{2/5} v^{−1/5}   (SPEC §1.5)
///   linear t_c = π sqrt(m_eff/k_n)
double contact_duration_estimate(ContactLaw law, double kn, double m_eff, double v);

/// Shortest contact over all species pairs and species–wall pairs at impact speed v, s.
double shortest_contact(const ContactModel& model, double v);

}  // namespace demix
