/* The plant's step with its outputs, for B cases in one call (included by _etdrk4.c).
 *
 * The arithmetic of physics/batch.py, in its order: the wheel requests (motor_request), their
 * limits (wheel_limits), a failed wheel's torques (wheel_failure.WheelFailure.torques), the
 * ETDRK4 substeps (batch_core), then what the plant publishes (lvlh_attitude, euler_zxy,
 * body_rate_lvlh, wheel_speed, tip_deflection and the orbit sample of orbit.KeplerOrbit._sample).
 * Every operation is one numpy does element by element (+ - * / sqrt, minimum and maximum with
 * their tie and NaN rules) or a libm function Python's math calls, on the same operands in the
 * same order: the results equal the Python reference's bit for bit (tests/test_plant_step.py).
 *
 * Per case b (all float64 C-contiguous unless said):
 *   wc (6 N + 7): A (3 x N, the wheel axes, row-major), P (N x 3, pinv(A), row-major), Js,
 *      t_max, h_max, the failed wheel's index (-1: none), its kind (0 no torque, 1 stuck,
 *      2 friction), from [s], the friction's growth [N m / s]
 *   T (nt x n): the booms' tip matrix (n modes; one for all cases when shared)
 *   Y (WO + 2 N + nt): q_lvlh_to_body (4), euler (3), omega_body_lvlh (3), wheel speed (N),
 *      wheel momentum (N), the wheels' momentum in body axes (3), tips (nt), the orbit sample
 *      (16: r, v, nu, radius, nu_dot, nu_ddot, q_mci_to_lvlh)
 *   F (2 N, bool): torque saturated (N), momentum saturated (N)
 */

#define NSAMPLE 16
#define WO (13 + NSAMPLE)

/* np.maximum and np.minimum: NaN if either is, the second operand on a tie */
static double nmax(double a, double b) { return (a > b || a != a) ? a : b; }
static double nmin(double a, double b) { return (a < b || a != a) ? a : b; }

/* KeplerOrbit._sample at t: r (3), v (3), nu, radius, nu_dot, nu_ddot, q_mci_to_lvlh (4) */
static void orbit_sample(const double *ob, double t, double *s)
{
    Ext o;
    double zero[3] = {0.0, 0.0, 0.0};
    orbit_of(ob, zero, &o);
    double E = position_mci(&o, t, s);
    double e = o.e, mu = o.mu, hh = o.hang;
    double nu = 2.0 * atan2(sqrt(1.0 + e) * sin(E / 2.0), sqrt(1.0 - e) * cos(E / 2.0));
    double r = o.a * (1.0 - e * cos(E));
    double cn = cos(nu), sn = sin(nu);
    double vs = sqrt(mu / (o.a * (1.0 - e * e)));
    double vp = -vs * sn, vq = vs * (e + cn);
    s[3] = o.C[0] * vp + o.C[1] * vq;
    s[4] = o.C[2] * vp + o.C[3] * vq;
    s[5] = o.C[4] * vp + o.C[5] * vq;
    s[6] = nu;
    s[7] = r;
    s[8] = hh / (r * r);
    double r_dot = mu / hh * e * sn;
    s[9] = -2.0 * hh * r_dot / pow(r, 3.0);
    double a = o.qp[0], b = o.qp[1], c = o.qp[2], d = o.qp[3];
    double sz = sin(0.5 * nu), cz = cos(0.5 * nu);
    s[12] = a * cz + b * sz;
    s[13] = b * cz - a * sz;
    s[14] = c * cz + d * sz;
    s[15] = d * cz - c * sz;
    s[10] = s[11] = 0.0;          /* (unused) */
}

/* The motor request, its limits and a failed wheel's torques for one case */
static void wheels_one(const double *x, double t, const double *wc, const double *u, const double *dw,
                       double dt, Py_ssize_t N, double *applied, unsigned char *tsat, unsigned char *msat)
{
    const double *A = wc, *P = wc + 3 * N;
    double Js = wc[6 * N], tmax = wc[6 * N + 1], hmax = wc[6 * N + 2];
    Py_ssize_t fw = (Py_ssize_t)wc[6 * N + 3];
    double hrel_fw = 0.0;
    for (Py_ssize_t j = 0; j < N; j++) {
        double at = A[j] * x[4] + A[N + j] * x[5] + A[2 * N + j] * x[6];
        double hrel = Js * (x[7 + j] / Js - at);
        double ureq = u[j];
        if (dw != NULL)
            ureq = u[j] - (P[3 * j] * dw[0] + P[3 * j + 1] * dw[1] + P[3 * j + 2] * dw[2]);
        double uc = nmin(nmax(ureq, -tmax), tmax);
        double lo = nmin((-hmax - hrel) / dt, 0.0), hi = nmax((hmax - hrel) / dt, 0.0);
        double um = nmin(nmax(uc, lo), hi);
        applied[j] = um;
        tsat[j] = fabs(ureq) > tmax;
        msat[j] = (um != uc) || (fabs(hrel) >= hmax * (1 - 1e-9));
        if (j == fw)
            hrel_fw = hrel;
    }
    if (fw >= 0 && t >= wc[6 * N + 5] - 1e-9) {
        double kind = wc[6 * N + 4];
        if (kind == 0.0)
            applied[fw] = 0.0;
        else if (kind == 1.0)
            applied[fw] = -hrel_fw / dt;
        else {                       /* friction against the relative spin, at most stopping it */
            double el = t - wc[6 * N + 5];
            el = el > 0.0 ? el : 0.0;
            double fr = wc[6 * N + 6] * el, lim = fabs(hrel_fw) / dt;
            applied[fw] = applied[fw] - copysign(lim < fr ? lim : fr, hrel_fw);
        }
    }
}

/* What one case publishes in the state x, with the orbit sample at its time */
static void outputs_one(const double *x, const double *wc, const double *T, Py_ssize_t N, Py_ssize_t n,
                        Py_ssize_t nt, const double *sample, double *y)
{
    const double *qml = sample + 12;
    double a = qml[0], b = qml[1], c = qml[2], d = qml[3];
    double e = x[0], f = x[1], g = x[2], h = x[3];
    double q0 = d * e - a * h - b * g + c * f, q1 = d * f - b * h - c * e + a * g;
    double q2 = d * g - c * h - a * f + b * e, q3 = d * h + a * e + b * f + c * g;
    if (q3 < 0) { q0 = -q0; q1 = -q1; q2 = -q2; q3 = -q3; }
    y[0] = q0; y[1] = q1; y[2] = q2; y[3] = q3;
    euler_one(y, y + 4);
    double r20 = 2.0 * (q0 * q2 - q1 * q3), r21 = 2.0 * (q1 * q2 + q0 * q3), r22 = 1.0 - 2.0 * (q0 * q0 + q1 * q1);
    double nn = sample[8];
    y[7] = x[4] - nn * r20;
    y[8] = x[5] - nn * r21;
    y[9] = x[6] - nn * r22;
    const double *A = wc;
    double Js = wc[6 * N];
    for (Py_ssize_t j = 0; j < N; j++) {
        double sp = x[7 + j] / Js - (A[j] * x[4] + A[N + j] * x[5] + A[2 * N + j] * x[6]);
        y[10 + j] = sp;
        y[10 + N + j] = Js * sp;
    }
    const double *hw = y + 10 + N;              /* rows_dot(A, hw) */
    for (int i = 0; i < 3; i++) {
        double s = A[i * N] * hw[0];
        for (Py_ssize_t j = 1; j < N; j++)
            s = s + A[i * N + j] * hw[j];
        y[10 + 2 * N + i] = s;
    }
    const double *eta = x + 7 + N;
    for (Py_ssize_t i = 0; i < nt; i++) {
        const double *row = T + i * n;
        double s = n > 0 ? eta[0] * row[0] : 0.0;     /* no mode (the booms held rigid): no deflection */
        for (Py_ssize_t k = 1; k < n; k++)
            s = s + eta[k] * row[k];
        y[13 + 2 * N + i] = s;
    }
    memcpy(y + 13 + 2 * N + nt, sample, NSAMPLE * sizeof(double));
}

/* outputs_one for B cases at their times; cases on one orbit at one time share its sample */
static void outputs_all(Py_ssize_t B, Py_ssize_t N, Py_ssize_t n, Py_ssize_t nt, int shared, const double *ob,
                        const double *wc, const double *T, const double *X, const double *tt, double *Y)
{
    Py_ssize_t nx = 7 + N + 2 * n, nw = 6 * N + 7, ny = WO + 2 * N + nt;
    double sample[NSAMPLE];
    for (Py_ssize_t b = 0; b < B; b++) {
        if (b == 0 || tt[b] != tt[b - 1] || memcmp(ob + b * NORB, ob + (b - 1) * NORB, NORB * sizeof(double)))
            orbit_sample(ob + b * NORB, tt[b], sample);
        outputs_one(X + b * nx, wc + b * nw, T + (shared ? 0 : b * nt * n), N, n, nt, sample, Y + b * ny);
    }
}

static int getb(PyObject *o, Py_buffer *b, Py_ssize_t n, const char *name)
{
    if (PyObject_GetBuffer(o, b, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | PyBUF_WRITABLE) < 0)
        return -1;
    if (b->itemsize != 1 || b->format == NULL || strcmp(b->format, "?") != 0 || b->len != n) {
        PyErr_Format(PyExc_ValueError, "_etdrk4.plant_step: %s must be bool with %zd values", name, n);
        PyBuffer_Release(b);
        return -1;
    }
    return 0;
}

enum { P_S, P_EPT, P_RQ, P_RE2Q, P_A, P_ORB, P_WC, P_T, P_X, P_t, P_U, P_DW, P_DE, P_XN, P_TN, P_AP, P_Y, NBUF };

/* plant_step(B, m, N, nt, substeps, shared, dt, has_dw, has_de, S, EPT, RQ, RE2Q, A, orb, wc, T,
   X, t, U, DW, DE, Xn, tn, applied, F, Y): one control period dt of B plants from (X, t) with
   the motor torques U and the disturbances DW (through the wheels) and DE (on the bus) held;
   the new states Xn, times tn = t + dt, the applied torques, the flags F and the outputs Y. */
static PyObject *plant_step(PyObject *self, PyObject *args)
{
    Py_ssize_t B, m, N, nt, substeps;
    int shared, has_dw, has_de;
    double dt;
    PyObject *o[NBUF], *oF;
    if (!PyArg_ParseTuple(args, "nnnnnpdppOOOOOOOOOOOOOOOOOO", &B, &m, &N, &nt, &substeps, &shared, &dt, &has_dw,
                          &has_de, &o[P_S], &o[P_EPT], &o[P_RQ], &o[P_RE2Q], &o[P_A], &o[P_ORB], &o[P_WC], &o[P_T],
                          &o[P_X], &o[P_t], &o[P_U], &o[P_DW], &o[P_DE], &o[P_XN], &o[P_TN], &o[P_AP], &oF,
                          &o[P_Y]))
        return NULL;
    if (B < 1 || m < 3 || (m - 3) % 2 || N < 1 || nt < 0 || substeps < 1) {
        PyErr_SetString(PyExc_ValueError, "_etdrk4.plant_step: B, m, N, nt, substeps");
        return NULL;
    }
    Py_ssize_t n = (m - 3) / 2, nx = 7 + N + m - 3, Bm = shared ? 1 : B;
    const Py_ssize_t len[NBUF] = {Bm * 18 * m, Bm * (m + 9) * m, Bm * 18, Bm * 18, Bm * 3 * N, B * NORB,
                                  B * (6 * N + 7), Bm * nt * n, B * nx, B, B * N, B * 3, B * 3, B * nx, B, B * N,
                                  B * (WO + 2 * N + nt)};
    static const char *names[NBUF] = {"S", "EPT", "RQ", "RE2Q", "A", "orb", "wc", "T", "X", "t", "U", "DW", "DE",
                                      "Xn", "tn", "applied", "Y"};
    Py_buffer b[NBUF], bF;
    int got = 0, ok = 0;
    for (; got < NBUF; got++) {
        int writable = got >= P_XN;
        if (get(o[got], &b[got], len[got], writable, names[got]) < 0)
            goto done;
    }
    if (getb(oF, &bF, B * 2 * N, "F") < 0)
        goto done;
    {
        double *tt = PyMem_Malloc(sizeof(double) * (B + (substeps > 1 ? B * nx : 0)));
        if (tt == NULL) { PyErr_NoMemory(); goto doneF; }
        const double *X = b[P_X].buf, *t = b[P_t].buf, *wc = b[P_WC].buf, *U = b[P_U].buf;
        const double *DW = b[P_DW].buf, *DE = b[P_DE].buf, *ob = b[P_ORB].buf;
        double *Xn = b[P_XN].buf, *tn = b[P_TN].buf, *ap = b[P_AP].buf;
        unsigned char *F = bF.buf;
        for (Py_ssize_t k = 0; k < B; k++)
            wheels_one(X + k * nx, t[k], wc + k * (6 * N + 7), U + k * N, has_dw ? DW + 3 * k : NULL, dt, N,
                       ap + k * N, F + k * 2 * N, F + k * 2 * N + N);
        double h = dt / (double)substeps, *tmp = tt + B;
        int fail = 0;
        for (Py_ssize_t i = 0; i < substeps && !fail; i++) {
            for (Py_ssize_t k = 0; k < B; k++) tt[k] = t[k] + (double)i * h;
            if (i > 0) memcpy(tmp, Xn, sizeof(double) * B * nx);
            fail = batch_core(B, m, N, shared, b[P_S].buf, b[P_EPT].buf, b[P_RQ].buf, b[P_RE2Q].buf, b[P_A].buf,
                              i == 0 ? X : tmp, ap, Xn, tt, h, ob, DE) < 0;
        }
        (void)has_de;                 /* DE holds zeros when there is none (as the reference's TAU) */
        if (!fail) {
            for (Py_ssize_t k = 0; k < B; k++) tn[k] = t[k] + dt;
            outputs_all(B, N, n, nt, shared, ob, wc, b[P_T].buf, Xn, tn, b[P_Y].buf);
            ok = 1;
        }
        PyMem_Free(tt);
    }
doneF:
    PyBuffer_Release(&bF);
done:
    while (got-- > 0)
        PyBuffer_Release(&b[got]);
    if (!ok) return NULL;
    Py_RETURN_NONE;
}

/* plant_outputs(B, n, N, nt, shared, orb, wc, T, X, t, Y): the outputs Y of B plants in the
   states X at the times t (plant_step's, without a step) */
static PyObject *plant_outputs(PyObject *self, PyObject *args)
{
    Py_ssize_t B, n, N, nt;
    int shared;
    PyObject *oo[6];
    if (!PyArg_ParseTuple(args, "nnnnpOOOOOO", &B, &n, &N, &nt, &shared, &oo[0], &oo[1], &oo[2], &oo[3], &oo[4],
                          &oo[5]))
        return NULL;
    if (B < 1 || n < 0 || N < 1 || nt < 0) {
        PyErr_SetString(PyExc_ValueError, "_etdrk4.plant_outputs: B, n, N, nt");
        return NULL;
    }
    Py_ssize_t nx = 7 + N + 2 * n;
    const Py_ssize_t len[6] = {B * NORB, B * (6 * N + 7), (shared ? 1 : B) * nt * n, B * nx, B, B * (WO + 2 * N + nt)};
    static const char *names[6] = {"orb", "wc", "T", "X", "t", "Y"};
    Py_buffer b[6];
    int got = 0;
    for (; got < 6; got++)
        if (get(oo[got], &b[got], len[got], got == 5, names[got]) < 0)
            break;
    if (got == 6)
        outputs_all(B, N, n, nt, shared, b[0].buf, b[1].buf, b[2].buf, b[3].buf, b[4].buf, b[5].buf);
    int ok = got == 6;
    while (got-- > 0)
        PyBuffer_Release(&b[got]);
    if (!ok) return NULL;
    Py_RETURN_NONE;
}
