/*
 * road_regen_chain.c — the chain's currents (equations in road_regen_chain.h).
 * Defaults (plant.h): boost 10–60 V in, 52 V out, 600 W (§6.5); diode drop 0.8 V
 * (SKD 25, §6.2); R_rect fitted to figure 6.5 (see docs/model.md); efficiency assumed.
 */
#include "road_regen_chain.h"
#include "plant.h"

#include <math.h>

void rg_derive(rg_params *p, const double *s) {
  p->vd2 = 2.0 * s[PLANT_S_DIODE_DROP];
  p->r_rect = s[PLANT_S_RECT_R];
  p->vin_min = s[PLANT_S_BOOST_VIN_MIN];
  p->vin_max = s[PLANT_S_BOOST_VIN_MAX];
  p->vout = s[PLANT_S_BOOST_VOUT];
  p->pmax = s[PLANT_S_BOOST_PMAX];
  p->iin_max = s[PLANT_S_BOOST_IIN_MAX];
  p->eta = s[PLANT_S_BOOST_EFF];
}

void rg_charge(const rg_params *p, double e, double rw, double ve, double r0, double i_req, rg_out *o) {
  const double voc = e - p->vd2, rs = rw + p->r_rect;
  o->i_in = 0.0;
  o->v_rect = voc;
  o->i_chg = 0.0;
  o->v_bus = ve;
  if (!(voc > p->vin_min) || !(i_req > 0.0)) return;
  double i = p->iin_max;
  if (i_req < i) i = i_req;
  const double i_vmin = (voc - p->vin_min) / rs;
  if (i_vmin < i) i = i_vmin;
  double plim = p->pmax;
  if (r0 > 0.0) {
    double it = (p->vout - ve) / r0;
    if (it < 0.0) it = 0.0;
    const double pt = p->vout * it / p->eta;
    if (pt < plim) plim = pt;
  } else if (ve >= p->vout) {
    plim = 0.0;
  }
  const double disc = voc * voc - 4.0 * rs * plim;
  if (disc >= 0.0) {
    const double ip = 2.0 * plim / (voc + sqrt(disc));
    if (ip < i) i = ip;
  }
  if (!(i > 0.0)) return;
  const double vr = voc - rs * i;
  const double pb = p->eta * vr * i;
  const double ich = 2.0 * pb / (ve + sqrt(ve * ve + 4.0 * r0 * pb));
  o->i_in = i;
  o->v_rect = vr;
  o->i_chg = ich;
  o->v_bus = ve + r0 * ich;
}

double rg_resistive_load_current(const rg_params *p, double e, double rw, double r_load) {
  const double voc = e - p->vd2;
  return voc > 0.0 ? voc / (rw + p->r_rect + r_load) : 0.0;
}
