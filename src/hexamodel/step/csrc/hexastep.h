/* hexastep.c's interface: one sample of the legs (see hexastep.c for the layouts). */
#ifndef HEXASTEP_H
#define HEXASTEP_H

/* Where each group of hexamodel.step.contract.CONSTANTS starts in constants[]. */
#define HX_JOINTS 0          /* 36: per leg base joint b (3), platform joint a (3) [m] */
#define HX_MASS 36           /* payload mass [kg] */
#define HX_INERTIA 37        /* 6: inertia tensor entries xx yy zz xy xz yz [kg m^2] */
#define HX_COM 43            /* 3: centre of mass, platform frame [m] */
#define HX_GRAVITY 46        /* [m/s^2] */
#define HX_SCALE 47          /* platform joint-circle radius [m] */
#define HX_LEG_TERMS 48      /* 5: m_2, m_2 e_2, K, (m_1 e_1 - m_2 e_2) g, m_2 g */
#define HX_LEGS_HAVE_MASS 53 /* 0 or 1 */
#define HX_FRICTION 54       /* 3: viscous [N s/m], Coulomb [N], smoothing speed [m/s] */
#define HX_HAS_FRICTION 57   /* 0 or 1 */
#define HX_LIMITS 58         /* 5: min, max length [m], speed [m/s], force [N], condition */
#define HX_JOINT_AXES 63     /* 36: per leg base axis n_B (base frame), platform axis n_P
                                (platform frame), unit vectors */
#define HX_JOINT_LIMITS 99   /* 2: cos of the base, platform joints' angle limits; -2 none */
#define HEXASTEP_CONSTANTS 101
#define HEXASTEP_STATE 19
#define HEXASTEP_OUT 19

int hexastep_constants(void);
int hexastep_layout(void);
int hexastep_evaluate(const double *constants, const double *state, double *out);
/* The condition number of a 6x6 matrix from its rows' Gram matrix (hexastep.c). */
double hexastep_condition_of_rows(const double rows[6][6]);

#endif
