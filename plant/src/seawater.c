/* Sea water by TEOS-10 (hug/plant_water.h). */
#include <math.h>
#include <stddef.h>

#include "hug/plant_water.h"

/* Specific volume v(SA, CT, p) = sum v_ijk tau^i sigma^j pi^k, with
 * tau = CT / 40 degC, sigma = sqrt((SA + 24 g/kg) / (40.188617... g/kg))
 * (that is sqrt(SA u + 24 u), u = 1 / (40 x 35.16504 / 35)) and
 * pi = p / 10^4 dbar: the 75 coefficients of Roquet et al. (2015),
 * table of the specific volume, in m^3/kg.  Each row: powers of tau,
 * sigma, pi; coefficient. */
typedef struct {
  unsigned char i, j, k;
  double v;
} sw_term_t;

static const sw_term_t SW_SPECVOL[75] = {
    {0, 0, 0, 1.0769995862e-3},  {0, 0, 1, -6.0799143809e-5}, {0, 0, 2, 9.9856169219e-6},
    {0, 0, 3, -1.1309361437e-6}, {0, 0, 4, 1.0531153080e-7},  {0, 0, 5, -1.2647261286e-8},
    {0, 0, 6, 1.9613503930e-9},  {0, 1, 0, -3.1038981976e-4}, {0, 1, 1, 2.4262468747e-5},
    {0, 1, 2, -5.8484432984e-7}, {0, 1, 3, 3.6310188515e-7},  {0, 1, 4, -1.1147125423e-7},
    {0, 2, 0, 6.6928067038e-4},  {0, 2, 1, -3.4792460974e-5}, {0, 2, 2, -4.8122251597e-6},
    {0, 2, 3, 1.6746303780e-8},  {0, 3, 0, -8.5047933937e-4}, {0, 3, 1, 3.7470777305e-5},
    {0, 3, 2, 4.9263106998e-6},  {0, 4, 0, 5.8086069943e-4},  {0, 4, 1, -1.7322218612e-5},
    {0, 4, 2, -1.7811974727e-6}, {0, 5, 0, -2.1092370507e-4}, {0, 5, 1, 3.0927427253e-6},
    {0, 6, 0, 3.1932457305e-5},  {1, 0, 0, -1.5649734675e-5}, {1, 0, 1, 1.8505765429e-5},
    {1, 0, 2, -1.1736386731e-6}, {1, 0, 3, -3.6527006553e-7}, {1, 0, 4, 3.1454099902e-7},
    {1, 1, 0, 3.5009599764e-5},  {1, 1, 1, -9.5677088156e-6}, {1, 1, 2, -5.5699154557e-6},
    {1, 1, 3, -2.7295696237e-7}, {1, 2, 0, -4.3592678561e-5}, {1, 2, 1, 1.1100834765e-5},
    {1, 2, 2, 5.4620748834e-6},  {1, 3, 0, 3.4532461828e-5},  {1, 3, 1, -9.8447117844e-6},
    {1, 3, 2, -1.3544185627e-6}, {1, 4, 0, -1.1959409788e-5}, {1, 4, 1, 2.5909225260e-6},
    {1, 5, 0, 1.3864594581e-6},  {2, 0, 0, 2.7762106484e-5},  {2, 0, 1, -1.1716606853e-5},
    {2, 0, 2, 2.1305028740e-6},  {2, 0, 3, 2.8695905159e-7},  {2, 1, 0, -3.7435842344e-5},
    {2, 1, 1, -2.3678308361e-7}, {2, 1, 2, 3.9137387080e-7},  {2, 2, 0, 3.5907822760e-5},
    {2, 2, 1, 2.9283346295e-6},  {2, 2, 2, -6.5731104067e-7}, {2, 3, 0, -1.8698584187e-5},
    {2, 3, 1, -4.8826139200e-7}, {2, 4, 0, 3.8595339244e-6},  {3, 0, 0, -1.6521159259e-5},
    {3, 0, 1, 7.9279656173e-6},  {3, 0, 2, -4.6132540037e-7}, {3, 1, 0, 2.4141479483e-5},
    {3, 1, 1, -3.4558773655e-6}, {3, 1, 2, 7.7618888092e-9},  {3, 2, 0, -1.4353633048e-5},
    {3, 2, 1, 3.1655306078e-7},  {3, 3, 0, 2.2863324556e-6},  {4, 0, 0, 6.9111322702e-6},
    {4, 0, 1, -3.4102187482e-6}, {4, 0, 2, -6.3352916514e-8}, {4, 1, 0, -8.7595873154e-6},
    {4, 1, 1, 1.2956717783e-6},  {4, 2, 0, 4.3703680598e-6},  {5, 0, 0, -8.0539615540e-7},
    {5, 0, 1, 5.0736766814e-7},  {5, 1, 0, -3.3052758900e-7}, {6, 0, 0, 2.0543094268e-7},
};

#define SW_SFAC 0.0248826675584615     /* 1 / (40 x 35.16504 / 35), kg/g */
#define SW_OFFSET 5.971840214030754e-1 /* 24 g/kg x SW_SFAC */

/* The powers 0 to 7 of a, b and c. */
static void sw_powers(double a, double b, double c, double pa[8], double pb[8], double pc[8]) {
  pa[0] = pb[0] = pc[0] = 1.0;
  for (int n = 1; n < 8; n++) {
    pa[n] = pa[n - 1] * a;
    pb[n] = pb[n - 1] * b;
    pc[n] = pc[n - 1] * c;
  }
}

double plant_sw_rho(double sa, double ct, double p_dbar) {
  double s = sa * SW_SFAC + SW_OFFSET;
  if (s < 0.0) s = 0.0;
  double ps[8], pt[8], pp[8];
  sw_powers(sqrt(s), ct * 0.025, p_dbar * 1e-4, ps, pt, pp);
  double v = 0.0;
  for (int n = 0; n < 75; n++) {
    const sw_term_t *t = &SW_SPECVOL[n];
    v += t->v * pt[t->i] * ps[t->j] * pp[t->k];
  }
  return 1.0 / v;
}

int plant_sw_in_range(double sa, double ct, double p_dbar) {
  return sa >= 0.0 && sa <= 42.0 && ct >= -2.5 && ct <= 40.0 && p_dbar >= -1.0 && p_dbar <= 8000.0;
}

double plant_sw_sr_from_sp(double sp) {
  return sp * (35.16504 / 35.0);
}

/* ---- temperatures: the Gibbs function of TEOS-10 ---------------------------
 *
 * g(SA, t, p) = g_W(t, p) + g_S(SA, t, p), J/kg, with y = t / 40 degC,
 * z = p / 10^4 dbar and xi = sqrt(SA / 40.188617... g/kg) (xi^2 = SA x
 * SW_SFAC):
 *   - the pure water part g_W = sum_jk g_jk y^j z^k: the 41 coefficients of
 *     IAPWS (2009), "Supplementary Release on a Computationally Efficient
 *     Thermodynamic Formulation for Liquid Water for Oceanographic Use"
 *     (Feistel 2003), the rows i = 0 below;
 *   - the saline part g_S = sum_jk (g_1jk xi^2 ln xi + sum_i>=2 g_ijk xi^i)
 *     y^j z^k: the 64 coefficients of IAPWS (2008), "Release on the IAPWS
 *     Formulation 2008 for the Thermodynamic Properties of Seawater"
 *     (Feistel 2008), the rows i = 2..7 below and the two logarithmic ones
 *     (g_100, g_110; every other g_1jk is zero);
 * as TEOS-10 adopts them (IOC et al. 2010, the manual cited in
 * hug/plant_water.h); the same values as GSW's gsw_gibbs and marelac's
 * sw_gibbs.  Each row: powers of xi, y, z; coefficient in J/kg.
 *
 * The in-situ and Conservative Temperatures below use this, not the 75-term
 * specific volume: t from the 75-term enthalpy (cp0 CT plus the integral of
 * v over pressure, with dh/dCT = cp0 (T0 + t) / (T0 + pt)) is within
 * 1.2e-4 K of gsw.t_from_CT to 1000 dbar but 4.6e-3 K off at 42 g/kg,
 * 40 degC, 5000 dbar, outside the oceanographic funnel the polynomial was
 * fitted in; the Gibbs function is TEOS-10 itself. */
typedef struct {
  unsigned char i, j, k;
  double g;
} sw_gibbs_term_t;

static const sw_gibbs_term_t SW_GIBBS[103] = {
    {0, 0, 0, 101.342743139674},   {0, 0, 1, 100015.695367145},  {0, 0, 2, -2544.5765420363},
    {0, 0, 3, 284.517778446287},   {0, 0, 4, -33.3146754253611}, {0, 0, 5, 4.20263108803084},
    {0, 0, 6, -0.546428511471039}, {0, 1, 0, 5.90578347909402},  {0, 1, 1, -270.983805184062},
    {0, 1, 2, 776.153611613101},   {0, 1, 3, -196.51255088122},  {0, 1, 4, 28.9796526294175},
    {0, 1, 5, -2.13290083518327},  {0, 2, 0, -12357.785933039},  {0, 2, 1, 1455.0364540468},
    {0, 2, 2, -756.558385769359},  {0, 2, 3, 273.479662323528},  {0, 2, 4, -55.5604063817218},
    {0, 2, 5, 4.34420671917197},   {0, 3, 0, 736.741204151612},  {0, 3, 1, -672.50778314507},
    {0, 3, 2, 499.360390819152},   {0, 3, 3, -239.545330654412}, {0, 3, 4, 48.8012518593872},
    {0, 3, 5, -1.66307106208905},  {0, 4, 0, -148.185936433658}, {0, 4, 1, 397.968445406972},
    {0, 4, 2, -301.815380621876},  {0, 4, 3, 152.196371733841},  {0, 4, 4, -26.3748377232802},
    {0, 5, 0, 58.0259125842571},   {0, 5, 1, -194.618310617595}, {0, 5, 2, 120.520654902025},
    {0, 5, 3, -55.2723052340152},  {0, 5, 4, 6.48190668077221},  {0, 6, 0, -18.9843846514172},
    {0, 6, 1, 63.5113936641785},   {0, 6, 2, -22.2897317140459}, {0, 6, 3, 8.17060541818112},
    {0, 7, 0, 3.05081646487967},   {0, 7, 1, -9.63108119393062}, {2, 0, 0, 1416.27648484197},
    {2, 0, 1, -3310.49154044839},  {2, 0, 2, 384.794152978599},  {2, 0, 3, -96.5324320107458},
    {2, 0, 4, 15.8408172766824},   {2, 0, 5, -2.62480156590992}, {2, 1, 0, 168.072408311545},
    {2, 1, 1, 729.116529735046},   {2, 1, 2, -343.956902961561}, {2, 1, 3, 124.687671116248},
    {2, 1, 4, -31.656964386073},   {2, 1, 5, 7.04658803315449},  {2, 2, 0, 880.031352997204},
    {2, 2, 1, -860.764303783977},  {2, 2, 2, 337.409530269367},  {2, 2, 3, -178.314556207638},
    {2, 2, 4, 44.2040358308},      {2, 2, 5, -7.92001547211682}, {2, 3, 0, -225.267649263401},
    {2, 3, 1, 694.244814133268},   {2, 3, 2, -204.889641964903}, {2, 3, 3, 113.561697840594},
    {2, 3, 4, -11.1282734326413},  {2, 4, 0, 91.4260447751259},  {2, 4, 1, -297.728741987187},
    {2, 4, 2, 74.726141138756},    {2, 4, 3, -36.4872919001588}, {2, 5, 0, -21.6603240875311},
    {2, 6, 0, 2.13016970847183},   {3, 0, 0, -2432.14662381794}, {3, 0, 1, 199.459603073901},
    {3, 0, 2, -52.2940909281335},  {3, 0, 3, 68.0444942726459},  {3, 0, 4, -3.41251932441282},
    {3, 1, 0, -493.407510141682},  {3, 1, 1, -175.292041186547}, {3, 1, 2, 83.1923927801819},
    {3, 1, 3, -29.483064349429},   {3, 2, 0, -43.0664675978042}, {3, 2, 1, 383.058066002476},
    {3, 2, 2, -54.1917262517112},  {3, 2, 3, 25.6398487389914},  {3, 3, 0, -10.0227370861875},
    {3, 3, 1, -460.319931801257},  {3, 4, 0, 0.875600661808945}, {3, 4, 1, 234.565187611355},
    {4, 0, 0, 2025.80115603697},   {4, 0, 1, -54.7919133532887}, {4, 0, 2, -4.08193978912261},
    {4, 0, 3, -30.1755111971161},  {4, 1, 0, 543.835333000098},  {4, 1, 1, -22.6683558512829},
    {4, 2, 0, -68.5572509204491},  {4, 3, 0, 49.3667694856254},  {4, 4, 0, -17.1397577419788},
    {4, 5, 0, 2.49697009569508},   {5, 0, 0, -1091.66841042967}, {5, 0, 1, 36.0284195611086},
    {5, 1, 0, -196.028306689776},  {6, 0, 0, 374.60123787784},   {6, 1, 0, 36.7571622995805},
    {7, 0, 0, -48.5891069025409},
};
#define SW_G100 5812.81456626732 /* xi^2 ln xi */
#define SW_G110 851.226734946706 /* xi^2 ln xi y */

#define SW_T0 273.15            /* K at 0 degC */
#define SW_CP0 3991.86795711963 /* J/(kg K): TEOS-10's cp0, CT = h0 / cp0 */

typedef struct {
  double g, g_t, g_tt; /* J/kg, J/(kg K), J/(kg K^2) */
} sw_gibbs_t;

/* The Gibbs function and its first two derivatives in temperature. */
static void sw_gibbs(double sa, double t, double p_dbar, sw_gibbs_t *out) {
  double x2 = sa > 0.0 ? sa * SW_SFAC : 0.0;
  double px[8], py[8], pz[8], x = sqrt(x2), y = t * 0.025;
  sw_powers(x, y, p_dbar * 1e-4, px, py, pz);
  double g = 0.0, gy = 0.0, gyy = 0.0;
  for (int n = 0; n < 103; n++) {
    const sw_gibbs_term_t *c = &SW_GIBBS[n];
    double a = c->g * px[c->i] * pz[c->k];
    unsigned j = c->j;
    g += a * py[j];
    if (j >= 1) gy += a * (double)j * py[j - 1];
    if (j >= 2) gyy += a * (double)(j * (j - 1)) * py[j - 2];
  }
  if (x2 > 0.0) {
    double l = x2 * log(x);
    g += l * (SW_G100 + SW_G110 * y);
    gy += l * SW_G110;
  }
  out->g = g;
  out->g_t = gy * 0.025;
  out->g_tt = gyy * 0.025 * 0.025;
}

/* Newton's method on a temperature, with the exact derivative: each step's
 * error is about c e^2 of the one before, |c| = |g_ttt / (2 g_tt)| below
 * 0.01 1/K, so after a step below 1e-6 K the error is below 1e-14 K; it
 * stops there, after 1 to 3 steps from the guesses below (a temperature
 * 0 to 2 K away), at most 12. */
#define SW_NEWTON_STEPS 12
#define SW_NEWTON_TOL 1e-6

/* Potential temperature at p_ref of water at (SA, t, p): the temperature of
 * the same entropy, -g_t, at p_ref. */
static double sw_pt_from_t(double sa, double t, double p_dbar, double p_ref) {
  sw_gibbs_t at, r;
  sw_gibbs(sa, t, p_dbar, &at);
  double pt = t;
  for (int n = 0; n < SW_NEWTON_STEPS; n++) {
    sw_gibbs(sa, pt, p_ref, &r);
    double step = (r.g_t - at.g_t) / r.g_tt;
    pt -= step;
    if (fabs(step) < SW_NEWTON_TOL) break;
  }
  return pt;
}

/* Potential enthalpy h0 = g - (T0 + pt) g_t at p = 0, and dh0/dpt. */
static double sw_h0(double sa, double pt, double *dh0) {
  sw_gibbs_t r;
  sw_gibbs(sa, pt, 0.0, &r);
  if (dh0) *dh0 = -(SW_T0 + pt) * r.g_tt;
  return r.g - (SW_T0 + pt) * r.g_t;
}

/* Potential temperature (p_ref = 0) from Conservative Temperature. */
static double sw_pt_from_ct(double sa, double ct) {
  double pt = ct, h = SW_CP0 * ct;
  for (int n = 0; n < SW_NEWTON_STEPS; n++) {
    double d, step = (sw_h0(sa, pt, &d) - h) / d;
    pt -= step;
    if (fabs(step) < SW_NEWTON_TOL) break;
  }
  return pt;
}

double plant_sw_t_from_ct(double sa, double ct, double p_dbar) {
  return sw_pt_from_t(sa, sw_pt_from_ct(sa, ct), 0.0, p_dbar);
}

double plant_sw_ct_from_t(double sa, double t, double p_dbar) {
  return sw_h0(sa, sw_pt_from_t(sa, t, p_dbar, 0.0), NULL) / SW_CP0;
}
