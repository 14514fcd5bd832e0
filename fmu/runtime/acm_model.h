/* acausal FMU runtime: the interface between the generated model (model.c, written by
 * acausal.fmu from a compiled model) and the hand-written runtime (acm_*.c).
 *
 * The model is a set of CasADi-generated functions of
 *   x  states, z  algebraic iteration variables, p  parameters (all, dependent ones
 *   included), d  discrete-time values (event conditions, discrete variables, pre()
 *   values, inputs, homotopy lambda, initial()), t  time
 * plus tables (sizes, names, value references, event and when-clause data).
 */
#ifndef ACM_MODEL_H
#define ACM_MODEL_H

typedef long long acm_int;
typedef int (*acm_fn)(const double **arg, double **res, acm_int *iw, double *w, int mem);
typedef int (*acm_fn_work)(acm_int *sz_arg, acm_int *sz_res, acm_int *sz_iw, acm_int *sz_w);

/* generated functions; running functions take (x, z, p, d, t) */
enum {
    ACM_F_ODE,      /* der(x) */
    ACM_F_ALG,      /* residuals of the torn loops, 0 = alg */
    ACM_F_ALGZ,     /* d alg / d z, dense nz x nz, column major */
    ACM_F_OUT,      /* values of every exposed model variable */
    ACM_F_CROSS,    /* [crossing (zero) functions; magnitudes of the relations' sides] */
    ACM_F_TCROSS,   /* [crossings; d crossings / d t] */
    ACM_F_UPD,      /* discrete equations (values for d[upd_d]) */
    ACM_F_WHENC,    /* when-clause conditions */
    ACM_F_WHENV,    /* reinit and assignment values of all when-clauses */
    ACM_F_PRE,      /* values of the variables behind pre() entries */
    ACM_F_JAC,      /* [d ode/d x (nx*nx), d ode/d z (nx*nz), d alg/d x (nz*nx)], dense */
    ACM_F_ASSERT,   /* assert conditions (> 0.5 holds) */
    ACM_F_INIRES,   /* initial system residuals of (zi, p, d, t, s) */
    ACM_F_INIJAC,   /* their Jacobian in zi, dense */
    ACM_F_INIPT,    /* (x, z) at the initial point */
    ACM_F_INIGUESS, /* start values of zi from (p, s) */
    ACM_F_INIRED,   /* redundant initial equations (must be 0 at the solution) */
    ACM_F_PBIND,    /* all parameters from the independent ones */
    ACM_F_GUARD,    /* parameter checks (min, max, nonzero, validate()) */
    ACM_F_DD,       /* (x, z, p, d, t, dx, du, dz) -> ([d ode; d outputs], d alg): forward
                     * directional derivatives in the direction (dx, du, dz) */
    ACM_NFN
};

enum { ACM_D_CONDITION = 0, ACM_D_DISCRETE = 1, ACM_D_PRE = 2, ACM_D_INPUT = 3,
       ACM_D_SPECIAL = 4, ACM_D_LOOKUP = 5 };

/* what a value reference designates */
enum { ACM_VK_TIME = 0, ACM_VK_PARAM = 1, ACM_VK_CPARAM = 2, ACM_VK_VAR = 3,
       ACM_VK_EVIND = 4, ACM_VK_CONST = 5 };
enum { ACM_T_REAL = 0, ACM_T_BOOL = 1, ACM_T_INT = 2, ACM_T_STRING = 3 };

typedef struct {
    const char *name;           /* model identifier */
    const char *token;          /* GUID / instantiation token */
    int nx, nz, np, npi, nd, nout, ncross, nupd, nwhen, nwhenv, npre, nzi, nred, nguard,
        nassert, nstart, nvr, nev, ncond, nlookup, nconst, nconststr;
    int nu, ny;                 /* continuous inputs (d[kind input]), outputs */
    const acm_fn *fn;
    const acm_fn_work *fn_work;
    /* parameters */
    const double *pi_default;   /* npi */
    const int *pi_tunable;      /* npi */
    const int *pi_p;            /* npi: index in p */
    const char *const *p_name;  /* np */
    /* states */
    const double *x_nominal;    /* nx */
    const char *const *x_name;  /* nx */
    const char *const *z_name;  /* nz */
    /* crossings */
    const int *cross_strict;    /* ncross */
    const int *cross_affine;    /* ncross: relation of time (and parameters) only, affine */
    const int *ev_cross;        /* nev: event indicator -> crossing */
    const char *const *cross_text;
    /* discrete values */
    const int *d_kind;          /* nd */
    const double *d_start;      /* nd: start value (used unless d_start_idx >= 0) */
    const int *d_start_idx;     /* nd: index in the start vector, or -1 */
    int d_lambda, d_initial;
    const int *cond_d;          /* ncond: d index of each condition (crossing k <-> cond k) */
    const int *upd_d;           /* nupd */
    const int *pre_d;           /* npre */
    /* when-clauses */
    const int *when_off;        /* nwhen+1: offsets into the value vector of ACM_F_WHENV */
    const int *when_nreinit;    /* nwhen */
    const int *when_target;     /* nwhenv: x index (reinit) or d index (assignment) */
    const int *when_initial;    /* nwhen: condition depends on initial() */
    const char *const *when_terminate; /* nwhen: message or NULL */
    const char *const *when_origin;
    /* initialisation */
    int uses_homotopy;
    const char *const *ini_res_text; /* nzi */
    const char *const *ini_red_text; /* nred */
    const char *const *ini_z_name;   /* nzi */
    const char *const *alg_text;     /* nz */
    const char *const *guard_text;   /* nguard */
    const double *guard_expect;      /* nguard: 1 or 0 */
    const char *const *assert_text;  /* nassert */
    const int *assert_level;         /* nassert: 0 error, 1 warning */
    const double *start_default;     /* nstart */
    /* value references 0..nvr-1 */
    const int *vr_kind;
    const int *vr_index;        /* index in p_i, p, out, event indicators */
    const int *vr_type;
    const int *vr_input_d;      /* d index of a top-level input, or -1 */
    const int *vr_start;        /* index in the start vector (settable start), or -1 */
    const char *const *vr_name;
    /* directional derivatives: per value reference the state index (vr is a state), the
     * state index of the derivative (vr is der(x)), the position among the outputs and
     * among the inputs of ACM_F_DD, or -1 */
    const int *vr_state, *vr_der, *vr_output, *vr_u;
    const double *const_value;  /* structural parameters (constants): numbers */
    const char *const *const_string;  /* and strings */
    double default_tolerance;
    /* time tables: piecewise polynomials whose origin and coefficients are discrete values
     * (d[lk_t0_d], d[lk_coef_d...]) set from the piece that holds at t */
    const int *lk_t0_d;         /* nlookup */
    const int *lk_coef_off;     /* nlookup+1: offsets into lk_coef_d */
    const int *lk_coef_d;
    const int *lk_piece_off;    /* nlookup+1: offsets into the piece arrays */
    const int *lk_coef_base;    /* nlookup+1: offsets of each table's pieces in lk_coef */
    const char *const *lk_end_note; /* what comes after the last piece */
    const double *lk_begin, *lk_next, *lk_origin;  /* per piece */
    const double *lk_coef;      /* per piece, (lk_coef_off[l+1] - lk_coef_off[l]) values */
} acm_model_t;

extern const acm_model_t acm_model;

#endif
