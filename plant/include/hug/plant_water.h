/* Sea water by TEOS-10, the international thermodynamic equation of
 * seawater (IOC, SCOR and IAPSO 2010, "The international thermodynamic
 * equation of seawater - 2010", Manuals and Guides 56, UNESCO).
 *
 * Inputs are TEOS-10's variables: Absolute Salinity SA (g/kg),
 * Conservative Temperature CT (degC, ITS-90) and sea pressure p (dbar,
 * absolute pressure less 10.1325 dbar); in-situ temperature t (degC) where
 * a function says so.  Pure functions: no allocation, no
 * state, no I/O; safe from any thread. */
#ifndef HUG_PLANT_WATER_H
#define HUG_PLANT_WATER_H

/* In-situ density, kg/m^3, from the 75-term polynomial for specific volume
 * of Roquet, Madec, McDougall and Barker (2015), "Accurate polynomial
 * expressions for the density and specific volume of seawater using the
 * TEOS-10 standard", Ocean Modelling 90, 29-43: within 0.0005 kg/m^3 of
 * the full TEOS-10 Gibbs function in the oceanographic range (0-42 g/kg,
 * -2-40 degC, 0-8000 dbar), the same polynomial as GSW's gsw_rho.
 * Outside that range the value is an extrapolation: callers check ranges
 * (plant_water_in_range). */
double plant_sw_rho(double sa, double ct, double p_dbar);

/* The oceanographic range of plant_sw_rho: 1 when SA in [0, 42] g/kg, CT
 * in [-2.5, 40] degC and p in [-1, 8000] dbar, else 0. */
int plant_sw_in_range(double sa, double ct, double p_dbar);

/* Reference-Composition Salinity from Practical Salinity (Millero et al.
 * 2008): SR = SP x 35.16504 / 35 g/kg.  Used as Absolute Salinity where the
 * Absolute Salinity Anomaly is not known (it needs a position and an
 * atlas; in the open ocean it is below 0.03 g/kg, about 0.02 kg/m^3). */
double plant_sw_sr_from_sp(double sp);

/* In-situ temperature t (degC, ITS-90) of water of Absolute Salinity SA
 * and Conservative Temperature CT at sea pressure p (dbar): the potential
 * temperature pt (reference pressure 0) whose potential enthalpy is
 * cp0 x CT (cp0 = 3991.86795711963 J/(kg K)), then the temperature at p of
 * the same entropy, both by Newton's method on TEOS-10's Gibbs function
 * (IAPWS-08 for the saline part, IAPWS-09 for pure water).  Within 1e-9 K
 * of gsw.t_from_CT over 0-42 g/kg, -2-40 degC, 0-5000 dbar (the test
 * water_oracle).  Pure arithmetic: no allocation, safe in the real-time
 * path (four to seven evaluations of the 105-term Gibbs function, about
 * 2 us); outside plant_sw_in_range an extrapolation. */
double plant_sw_t_from_ct(double sa, double ct, double p_dbar);

/* Conservative Temperature (degC) from in-situ temperature t (degC) at sea
 * pressure p (dbar): the inverse of plant_sw_t_from_ct (the potential
 * temperature of the same entropy at p = 0, then its potential enthalpy
 * over cp0); plant_sw_t_from_ct(SA, plant_sw_ct_from_t(SA, t, p), p) is t
 * within 1e-10 K.  Within 1e-9 K of gsw.CT_from_t over the same range.
 * Pure arithmetic, no allocation. */
double plant_sw_ct_from_t(double sa, double t, double p_dbar);

#endif
