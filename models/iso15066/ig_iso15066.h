/* ig_iso15066: the ISO/TS 15066:2016 Annex A two-body model, a second,
 * selectable limit basis next to the paper's collision model
 * (models/collision). Freestanding; the numeric functions are templated
 * (ig_iso15066_*_f in float for the firmware, *_d in double for the host).
 *
 * Model (Annex A.3/A.4, [S1] below): the robot's effective mass m_R and the
 * body region's effective mass m_H meet through the region's spring k. The
 * energy transferred, E = 1/2 mu v^2 with mu = (1/m_H + 1/m_R)^-1, is stored
 * in the spring, E = F^2 / (2 k), so the peak force at speed v is
 *     F = v * sqrt(mu * k)
 * and the largest relative speed that keeps F at or below a limit F_max is
 *     v_max = F_max / sqrt(mu * k).
 * ISO writes m_R = M/2 + m_L (half the moving robot mass plus the payload);
 * this project passes the reflected mass along the motion instead
 * (eq. 3 of the paper, models/rbd), which is the quantity both models share.
 *
 * Limits: quasi-static F_s from Table A.2 [S1, S2]; the transient limit is
 * 2 * F_s (Table A.2, footnote c [S2]). ISO gives no transient value for
 * skull/forehead and face: clause A.3.2 says transient contact there is not
 * permissible [S2]. ig_iso15066_transient_permitted() reports that; a
 * transient request for such a region gets the QUASI-STATIC limit (the
 * smaller force, so the lower speed: the safe side), and callers that must
 * rule such contact out altogether should test the flag.
 *
 * Contact cases: the paper's FREE case (the body recoils) is ISO's
 * transient contact; CLAMPED (the body cannot move away) is ISO's
 * quasi-static contact. The *_case functions below take an
 * ig_contact_case and pick the limit that way, so the ISO basis is called
 * with the same arguments as ig_collision_max_safe_speed.
 * [U] For clamping, ISO keeps m_H in mu; treating the clamped body as
 * immovable (mu = m_R) would give a lower speed. We follow the standard's
 * formula as written and say so here.
 *
 * Sources (the citation labels of docs/model.md):
 *  [S1] ISO/TS 15066:2016, Annex A: Table A.2 (quasi-static pressure and
 *       force limits), Table A.3 (effective spring constant k and effective
 *       mass m_H per region), A.4 (E = F^2/(2k) = 1/2 mu v^2,
 *       mu = (1/m_H + 1/m_R)^-1, v_rel,max = F_max / sqrt(mu k)); the same
 *       formula is quoted by the safety.stimba.sk PFL page.
 *  [S2] Provenance as summarised from the standard: pressures from the
 *       Univ. Mainz pain-onset study (100 adults, 75th percentile), forces
 *       from a literature review (lowest energy giving AIS 1); adult values
 *       only; transient = 2x quasi-static (Table A.2 footnote c); no
 *       transient contact with skull/forehead or face (A.3.2).
 *  Table A.3 k was determined for a contact area of about 1 cm^2 ([S1] as
 *  noted on the stimba page); the area term of A.4 is not modelled here. */
#ifndef IG_ISO15066_H
#define IG_ISO15066_H

#include <stdbool.h>

#include "models/core/ig_body.h"
#include "models/core/ig_status.h"
#include "models/iso15066/ig_iso15066_regions.h"

/* Region list, names and the A.3.2 flag: ig_iso15066_regions.h. */

#define IG_TMPL_REAL float
#define IG_TMPL_SFX(n) n##_f
#include "models/iso15066/ig_iso15066_tmpl.h"
#undef IG_TMPL_REAL
#undef IG_TMPL_SFX

#define IG_TMPL_REAL double
#define IG_TMPL_SFX(n) n##_d
#include "models/iso15066/ig_iso15066_tmpl.h"
#undef IG_TMPL_REAL
#undef IG_TMPL_SFX

#endif
