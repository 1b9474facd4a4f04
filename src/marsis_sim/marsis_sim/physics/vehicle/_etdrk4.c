/* One ETDRK4 step of the flexible vehicle under gravity gradient, compiled.
 *
 * The same arithmetic, in the same order, as FlexibleSpacecraft.step (dynamics.py) with the
 * external torque of PlantModel.external_torque (the held disturbance plus the gravity
 * gradient of orbit.gravity_gradient_torque_q at the position from KeplerOrbit._solve_kepler),
 * so that the two agree to round-off (tests/test_kernel.py). The Python code is the reference
 * and the documentation; kernel.py says when this one is used.
 *
 * step(ST, EPT, RQ, RE2Q, A, x, u, out, t, h, orb, tau) -> None, all arrays float64 C-contiguous:
 *   ST (m, 18) = S transposed, EPT (m + 9, m) = EP transposed, RQ and RE2Q (6, 3), A (3, N) wheel axes,
 *   x and out (7 + N + m - 3,) states, u (N,) motor torques [N m], t and h [s],
 *   orb (26,) = [gravity gradient on (1/0), mu, J (9, row-major), a, e, n, t_periapsis,
 *   C (6: rows of the MCI-from-perifocal matrix, first two columns), h (the specific angular
 *   momentum), q_pqw (4: q_mci_to_pqw * q_z(pi / 2))],
 *   tau (3,) the held external disturbance [N m, body].
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <string.h>

#define NORB 26

typedef struct {
    double mu, J[9], a, e, n, tp, C[6], b, hang, qp[4];
    int gg;
    double tau[3];
} Ext;

/* Python's float modulo (the result takes the sign of the divisor) */
static double py_mod(double x, double w)
{
    double m = fmod(x, w);
    if (m != 0.0) {
        if ((w < 0) != (m < 0))
            m += w;
    } else {
        m = copysign(0.0, w);
    }
    return m;
}

/* KeplerOrbit._solve_kepler and _position: Halley from Smith's starter, position in MCI;
   returns the eccentric anomaly */
static double position_mci(const Ext *o, double t, double r[3])
{
    const double e = o->e, pi = 3.14159265358979311600;
    double M = py_mod(o->n * (t - o->tp) + pi, 2.0 * pi) - pi;
    double E;
    if (e < 0.8) {
        double sM = sin(M);
        E = M + e * sM / (1.0 - sin(M + e) + sM);
    } else {
        E = (M != 0.0) ? copysign(pi, M) : 0.0;
    }
    for (int i = 0; i < 60; i++) {
        double s = sin(E), c = cos(E);
        double f = E - e * s - M, fp = 1.0 - e * c;
        double dE = -f / (fp - 0.5 * f * e * s / fp);
        E += dE;
        if (fabs(dE) < 1e-6)
            break;
    }
    double c = cos(E), s = sin(E);
    double x = o->a * (c - e), y = o->b * s;
    r[0] = o->C[0] * x + o->C[1] * y;
    r[1] = o->C[2] * x + o->C[3] * y;
    r[2] = o->C[4] * x + o->C[5] * y;
    return E;
}

/* PlantModel.external_torque: the held disturbance plus gravity_gradient_torque_q */
static void external(const Ext *o, const double r_[3], const double q[4], double out[3])
{
    double tx0 = o->tau[0], ty0 = o->tau[1], tz0 = o->tau[2];
    if (!o->gg) {
        out[0] = tx0; out[1] = ty0; out[2] = tz0;
        return;
    }
    double x = q[0], y = q[1], z = q[2], w = q[3];
    double rx = r_[0], ry = r_[1], rz = r_[2];
    double tx = 2.0 * (y * rz - z * ry), ty = 2.0 * (z * rx - x * rz), tz = 2.0 * (x * ry - y * rx);
    double bx = rx - w * tx + (y * tz - z * ty);
    double by = ry - w * ty + (z * tx - x * tz);
    double bz = rz - w * tz + (x * ty - y * tx);
    double r2 = bx * bx + by * by + bz * bz;
    double r = sqrt(r2);
    double ux = bx / r, uy = by / r, uz = bz / r;
    const double *J = o->J;
    double jx = J[0] * ux + J[1] * uy + J[2] * uz;
    double jy = J[3] * ux + J[4] * uy + J[5] * uz;
    double jz = J[6] * ux + J[7] * uy + J[8] * uz;
    double k = 3.0 * o->mu / (r2 * r);
    out[0] = tx0 + k * (uy * jz - uz * jy);
    out[1] = ty0 + k * (uz * jx - ux * jz);
    out[2] = tz0 + k * (ux * jy - uy * jx);
}

/* -omega x H - A u + tau_ext for the reduced stage r = [Hz z, omega], wheels A (h + k u) */
static void torque(const double r[6], double k, const double Au[3], const double Ah[3],
                   const double ext[3], double f[3])
{
    double H0 = r[0] + Ah[0] + k * Au[0], H1 = r[1] + Ah[1] + k * Au[1], H2 = r[2] + Ah[2] + k * Au[2];
    double w0 = r[3], w1 = r[4], w2 = r[5];
    f[0] = w2 * H1 - w1 * H2 - Au[0] + ext[0];
    f[1] = w0 * H2 - w2 * H0 - Au[1] + ext[1];
    f[2] = w1 * H0 - w0 * H1 - Au[2] + ext[2];
}

/* base + M f for a 6 x 3 matrix M */
static void stage(const double base[6], const double *M, const double f[3], double out[6])
{
    for (int i = 0; i < 6; i++)
        out[i] = base[i] + M[3 * i] * f[0] + M[3 * i + 1] * f[1] + M[3 * i + 2] * f[2];
}

/* 0.5 qs * [omega, 0] */
static void qdot(const double q[4], const double r[6], double d[4])
{
    double x = q[0], y = q[1], z = q[2], w = q[3];
    double a = 0.5 * r[3], b = 0.5 * r[4], c = 0.5 * r[5];
    d[0] = w * a + y * c - z * b;
    d[1] = w * b - x * c + z * a;
    d[2] = w * c + x * b - y * a;
    d[3] = -x * a - y * b - z * c;
}

static int get(PyObject *o, Py_buffer *b, Py_ssize_t n, int writable, const char *name)
{
    if (PyObject_GetBuffer(o, b, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0)) < 0)
        return -1;
    if (b->itemsize != 8 || b->format == NULL || strcmp(b->format, "d") != 0
        || (n >= 0 && b->len != n * 8)) {
        if (n >= 0)
            PyErr_Format(PyExc_ValueError, "_etdrk4.step: %s must be float64 with %zd values", name, n);
        else
            PyErr_Format(PyExc_ValueError, "_etdrk4.step: %s must be float64", name);
        PyBuffer_Release(b);
        return -1;
    }
    return 0;
}

static void orbit_of(const double *ob, const double *tau, Ext *o)
{
    o->gg = ob[0] != 0.0;
    o->mu = ob[1];
    for (int i = 0; i < 9; i++) o->J[i] = ob[2 + i];
    o->a = ob[11]; o->e = ob[12]; o->n = ob[13]; o->tp = ob[14];
    for (int i = 0; i < 6; i++) o->C[i] = ob[15 + i];
    o->b = o->a * sqrt(1.0 - o->e * o->e);
    o->hang = ob[21];
    for (int i = 0; i < 4; i++) o->qp[i] = ob[22 + i];
    o->tau[0] = tau[0]; o->tau[1] = tau[1]; o->tau[2] = tau[2];
}

/* the positions at t, t + h/2 and t + h (9 doubles) */
static void positions(const double *ob, double t, double h, double pos[9])
{
    Ext o;
    double zero[3] = {0.0, 0.0, 0.0};
    orbit_of(ob, zero, &o);
    position_mci(&o, t, pos);
    position_mci(&o, t + 0.5 * h, pos + 3);
    position_mci(&o, t + h, pos + 6);
}

/* The stages of one case's step: everything before the product with EP. Fills zf (m + 9:
   the reduced state, then the three stage torques) and dq (16: the quaternion rates d1, da,
   db, dc). ST is S transposed (m x 18): y = S z accumulated column by column, each y[i] summed
   over j in index order as a row product would (the 18 sums then run side by side). */
static void stages(const double *ST, const double *RQ, const double *RE2Q, const double *A, const double *x,
                   const double *u, double h, const double *ob, const double *tau, Py_ssize_t m, Py_ssize_t N,
                   double *zf, double dq[16], const double pos[9])
{
    Ext o;
    orbit_of(ob, tau, &o);
    const double *hw = x + 7;
    zf[0] = x[4]; zf[1] = x[5]; zf[2] = x[6];
    for (Py_ssize_t i = 3; i < m; i++) zf[i] = x[7 + N + i - 3];
    double Au[3] = {0, 0, 0}, Ah[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++)
        for (Py_ssize_t j = 0; j < N; j++) {
            Au[i] += A[i * N + j] * u[j];
            Ah[i] += A[i * N + j] * hw[j];
        }
    double y[18];
    for (int i = 0; i < 18; i++) y[i] = 0.0;
    for (Py_ssize_t j = 0; j < m; j++) {
        const double *col = ST + j * 18;
        double v = zf[j];
        for (int i = 0; i < 18; i++) y[i] += col[i] * v;
    }
    double hh = 0.5 * h;
    double q0[4] = {x[0], x[1], x[2], x[3]};
    const double *p0 = pos, *p1 = pos + 3, *p2 = pos + 6;
    double ext[3];
    double f1[3], fa[3], fb[3], fc[3];
    double *d1 = dq, *da = dq + 4, *db = dq + 8, *dc = dq + 12;
    double ra[6], rb[6], rc[6], tmp[6], qa[4], qb[4], qc[4], g[3];
    external(&o, p0, q0, ext);
    torque(y, 0.0, Au, Ah, ext, f1);
    qdot(q0, y, d1);
    stage(y + 6, RQ, f1, ra);
    for (int i = 0; i < 4; i++) qa[i] = q0[i] + hh * d1[i];
    external(&o, p1, qa, ext);
    torque(ra, hh, Au, Ah, ext, fa);
    qdot(qa, ra, da);
    stage(y + 6, RQ, fa, rb);
    for (int i = 0; i < 4; i++) qb[i] = q0[i] + hh * da[i];
    external(&o, p1, qb, ext);
    torque(rb, hh, Au, Ah, ext, fb);
    qdot(qb, rb, db);
    stage(y + 12, RE2Q, f1, tmp);
    for (int i = 0; i < 3; i++) g[i] = 2.0 * fb[i] - f1[i];
    stage(tmp, RQ, g, rc);
    for (int i = 0; i < 4; i++) qc[i] = q0[i] + h * db[i];
    external(&o, p2, qc, ext);
    torque(rc, h, Au, Ah, ext, fc);
    qdot(qc, rc, dc);
    for (int i = 0; i < 3; i++) {
        zf[m + i] = f1[i];
        zf[m + 3 + i] = fa[i] + fb[i];
        zf[m + 6 + i] = fc[i];
    }
}

/* zn_c = EP @ zf_c for nb cases of one matrix, as columns (vectorises; each zn_c[i] summed over
   j in index order, whatever nb: a column read once serves the nb cases). zf_c and zn_c are
   ld doubles apart. */
static void product(const double *EPT, const double *zf, double *zn, int nb, Py_ssize_t m, Py_ssize_t ld)
{
    for (int c = 0; c < nb; c++)
        for (Py_ssize_t i = 0; i < m; i++) zn[c * ld + i] = 0.0;
    for (Py_ssize_t j = 0; j < m + 9; j++) {
        const double *col = EPT + j * m;
        for (int c = 0; c < nb; c++) {
            double v = zf[c * ld + j];
            double *z = zn + c * ld;
            for (Py_ssize_t i = 0; i < m; i++) z[i] += col[i] * v;
        }
    }
}

/* The end of one case's step from zn = EP zf and the stage rates dq. */
static void finish(const double *x, const double *u, double *out, double h, Py_ssize_t m, Py_ssize_t N,
                   const double *zn, const double dq[16])
{
    const double *hw = x + 7, *d1 = dq, *da = dq + 4, *db = dq + 8, *dc = dq + 12;
    double k = h / 6.0, qn[4];
    for (int i = 0; i < 4; i++) qn[i] = x[i] + k * (d1[i] + 2.0 * (da[i] + db[i]) + dc[i]);
    double nq = sqrt(qn[0] * qn[0] + qn[1] * qn[1] + qn[2] * qn[2] + qn[3] * qn[3]);
    for (int i = 0; i < 4; i++) out[i] = qn[i] / nq;
    out[4] = zn[0]; out[5] = zn[1]; out[6] = zn[2];
    for (Py_ssize_t j = 0; j < N; j++) out[7 + j] = hw[j] + h * u[j];
    for (Py_ssize_t i = 3; i < m; i++) out[7 + N + i - 3] = zn[i];
}

/* One step of one case: the arithmetic of the Python reference, in its order. zf holds
   2 m + 9 doubles of scratch. */
static void step_one(const double *ST, const double *EPT, const double *RQ, const double *RE2Q,
                     const double *A, const double *x, const double *u, double *out, double h,
                     const double *ob, const double *tau, Py_ssize_t m, Py_ssize_t N, double *zf,
                     const double pos[9])
{
    double dq[16];
    stages(ST, RQ, RE2Q, A, x, u, h, ob, tau, m, N, zf, dq, pos);
    product(EPT, zf, zf + m + 9, 1, m, 0);
    finish(x, u, out, h, m, N, zf + m + 9, dq);
}

/* The ETDRK4 step of B cases: step_one's arithmetic for each. shared: one set of matrices for
   every case, the cases in blocks of BLOCK, each block's EP product reading the matrix once.
   -1 (MemoryError set) if the scratch cannot be had. */
static int batch_core(Py_ssize_t B, Py_ssize_t m, Py_ssize_t N, int shared, const double *S, const double *EPT,
                      const double *RQ, const double *RE2Q, const double *A, const double *x, const double *u,
                      double *out, const double *tt, double h, const double *ob, const double *tau)
{
    enum { BLOCK = 4 };
    Py_ssize_t nx = 7 + N + m - 3, ld = 2 * m + 9;
    double *zf = PyMem_Malloc(sizeof(double) * ld * BLOCK);
    if (zf == NULL) { PyErr_NoMemory(); return -1; }
    const Py_ssize_t k = shared ? 0 : 1;
    const int nblock = shared ? BLOCK : 1;
    double pos[9], dq[16 * BLOCK];
    for (Py_ssize_t b0 = 0; b0 < B; b0 += nblock) {
        int nb = (int)(B - b0 < nblock ? B - b0 : nblock);
        for (int c = 0; c < nb; c++) {
            Py_ssize_t b = b0 + c;
            /* cases on one orbit at one time share its three Kepler solutions */
            if (b == 0 || tt[b] != tt[b - 1] || memcmp(ob + b * NORB, ob + (b - 1) * NORB, NORB * sizeof(double)))
                positions(ob + b * NORB, tt[b], h, pos);
            stages(S + k * b * 18 * m, RQ + k * b * 18, RE2Q + k * b * 18, A + k * b * 3 * N, x + b * nx,
                   u + b * N, h, ob + b * NORB, tau + b * 3, m, N, zf + c * ld, dq + 16 * c, pos);
        }
        product(EPT + k * b0 * (m + 9) * m, zf, zf + m + 9, nb, m, ld);
        for (int c = 0; c < nb; c++) {
            Py_ssize_t b = b0 + c;
            finish(x + b * nx, u + b * N, out + b * nx, h, m, N, zf + c * ld + m + 9, dq + 16 * c);
        }
    }
    PyMem_Free(zf);
    return 0;
}

static PyObject *step(PyObject *self, PyObject *args)
{
    PyObject *oS, *oEPT, *oRQ, *oRE2Q, *oA, *ox, *ou, *oout, *oorb, *otau;
    double t, h;
    if (!PyArg_ParseTuple(args, "OOOOOOOOddOO", &oS, &oEPT, &oRQ, &oRE2Q, &oA, &ox, &ou, &oout,
                          &t, &h, &oorb, &otau))
        return NULL;
    Py_buffer bS, bEPT, bRQ, bRE2Q, bA, bx, bu, bout, borb, btau;
    int ok = 0;
    if (get(oS, &bS, -1, 0, "ST") < 0) return NULL;
    Py_ssize_t m = bS.len / 8 / 18;
    if (bS.len != 18 * m * 8) { PyErr_SetString(PyExc_ValueError, "_etdrk4.step: ST must be m x 18"); goto e0; }
    if (get(oEPT, &bEPT, (m + 9) * m, 0, "EPT") < 0) goto e0;
    if (get(oRQ, &bRQ, 18, 0, "RQ") < 0) goto e1;
    if (get(oRE2Q, &bRE2Q, 18, 0, "RE2Q") < 0) goto e2;
    if (get(oA, &bA, -1, 0, "A") < 0) goto e3;
    Py_ssize_t N = bA.len / 8 / 3;
    if (get(ox, &bx, 7 + N + m - 3, 0, "x") < 0) goto e4;
    if (get(ou, &bu, N, 0, "u") < 0) goto e5;
    if (get(oout, &bout, 7 + N + m - 3, 1, "out") < 0) goto e6;
    if (get(oorb, &borb, NORB, 0, "orb") < 0) goto e7;
    if (get(otau, &btau, 3, 0, "tau") < 0) goto e8;
    {
        double *zf = PyMem_Malloc(sizeof(double) * (2 * m + 9));
        if (zf == NULL) { PyErr_NoMemory(); goto e9; }
        double pos[9];
        positions(borb.buf, t, h, pos);
        step_one(bS.buf, bEPT.buf, bRQ.buf, bRE2Q.buf, bA.buf, bx.buf, bu.buf, bout.buf, h, borb.buf,
                 btau.buf, m, N, zf, pos);
        PyMem_Free(zf);
        ok = 1;
    }
e9: PyBuffer_Release(&btau);
e8: PyBuffer_Release(&borb);
e7: PyBuffer_Release(&bout);
e6: PyBuffer_Release(&bu);
e5: PyBuffer_Release(&bx);
e4: PyBuffer_Release(&bA);
e3: PyBuffer_Release(&bRE2Q);
e2: PyBuffer_Release(&bRQ);
e1: PyBuffer_Release(&bEPT);
e0: PyBuffer_Release(&bS);
    if (!ok) return NULL;
    Py_RETURN_NONE;
}

/* B cases at once, each with its own matrices (stacked along a leading axis; shared = 1:
   one set for every case, so that it stays in the cache), state, motor torques, time, orbit
   constants and held torque: step_one for each. */
static PyObject *step_batch(PyObject *self, PyObject *args)
{
    PyObject *oS, *oEPT, *oRQ, *oRE2Q, *oA, *ox, *ou, *oout, *ot, *oorb, *otau;
    double h;
    Py_ssize_t B, m, N;
    int shared;
    if (!PyArg_ParseTuple(args, "nnnpOOOOOOOOOdOO", &B, &m, &N, &shared, &oS, &oEPT, &oRQ, &oRE2Q, &oA, &ox, &ou,
                          &oout, &ot, &h, &oorb, &otau))
        return NULL;
    if (B < 1 || m < 3 || N < 1) { PyErr_SetString(PyExc_ValueError, "_etdrk4.step_batch: B, m, N"); return NULL; }
    Py_buffer bS, bEPT, bRQ, bRE2Q, bA, bx, bu, bout, bt, borb, btau;
    Py_ssize_t nx = 7 + N + m - 3, Bm = shared ? 1 : B;
    int ok = 0;
    if (get(oS, &bS, Bm * 18 * m, 0, "S") < 0) return NULL;
    if (get(oEPT, &bEPT, Bm * (m + 9) * m, 0, "EPT") < 0) goto f0;
    if (get(oRQ, &bRQ, Bm * 18, 0, "RQ") < 0) goto f1;
    if (get(oRE2Q, &bRE2Q, Bm * 18, 0, "RE2Q") < 0) goto f2;
    if (get(oA, &bA, Bm * 3 * N, 0, "A") < 0) goto f3;
    if (get(ox, &bx, B * nx, 0, "x") < 0) goto f4;
    if (get(ou, &bu, B * N, 0, "u") < 0) goto f5;
    if (get(oout, &bout, B * nx, 1, "out") < 0) goto f6;
    if (get(ot, &bt, B, 0, "t") < 0) goto f7;
    if (get(oorb, &borb, B * NORB, 0, "orb") < 0) goto f8;
    if (get(otau, &btau, B * 3, 0, "tau") < 0) goto f9;
    if (batch_core(B, m, N, shared, bS.buf, bEPT.buf, bRQ.buf, bRE2Q.buf, bA.buf, bx.buf, bu.buf, bout.buf,
                   bt.buf, h, borb.buf, btau.buf) == 0)
        ok = 1;
    PyBuffer_Release(&btau);
f9: PyBuffer_Release(&borb);
f8: PyBuffer_Release(&bt);
f7: PyBuffer_Release(&bout);
f6: PyBuffer_Release(&bu);
f5: PyBuffer_Release(&bx);
f4: PyBuffer_Release(&bA);
f3: PyBuffer_Release(&bRE2Q);
f2: PyBuffer_Release(&bRQ);
f1: PyBuffer_Release(&bEPT);
f0: PyBuffer_Release(&bS);
    if (!ok) return NULL;
    Py_RETURN_NONE;
}

/* physics.batch.euler_zxy for one quaternion: (roll, pitch, yaw), with libm's asin and atan2
   (those math.asin and math.atan2 call) on the same operands in the same order */
static void euler_one(const double *q, double *out)
{
    double x = q[0], y = q[1], z = q[2], w = q[3];
    double s = 2.0 * (y * z + x * w);
    if (s == s) {                         /* np.maximum then np.minimum (NaN stays NaN) */
        s = s > -1.0 ? s : -1.0;
        s = s < 1.0 ? s : 1.0;
    }
    out[0] = asin(s);
    out[1] = atan2(-2.0 * (x * y - z * w), 1.0 - 2.0 * (x * x + z * z));
    out[2] = atan2(-2.0 * (x * z - y * w), 1.0 - 2.0 * (x * x + y * y));
}

#include "plant_step.h"

/* physics.batch.euler_zxy: (roll, pitch, yaw) of n scalar-last quaternions, with libm's asin
   and atan2 (those math.asin and math.atan2 call) on the same operands in the same order. */
static PyObject *euler_zxy(PyObject *self, PyObject *args)
{
    PyObject *oq, *oout;
    Py_ssize_t n;
    if (!PyArg_ParseTuple(args, "nOO", &n, &oq, &oout))
        return NULL;
    Py_buffer bq, bout;
    if (get(oq, &bq, 4 * n, 0, "q") < 0) return NULL;
    if (get(oout, &bout, 3 * n, 1, "out") < 0) { PyBuffer_Release(&bq); return NULL; }
    const double *q = bq.buf;
    double *out = bout.buf;
    for (Py_ssize_t i = 0; i < n; i++)
        euler_one(q + 4 * i, out + 3 * i);
    PyBuffer_Release(&bout);
    PyBuffer_Release(&bq);
    Py_RETURN_NONE;
}

static PyMethodDef methods[] = {
    {"euler_zxy", euler_zxy, METH_VARARGS, "Z-X-Y Euler angles of n quaternions (physics.batch.euler_zxy)."},
    {"step", step, METH_VARARGS, "One ETDRK4 step of the flexible vehicle (see the module source)."},
    {"step_batch", step_batch, METH_VARARGS, "The ETDRK4 step of B cases, each with its own matrices."},
    {"plant_step", plant_step, METH_VARARGS, "The plant step of B cases with its outputs (plant_step.h)."},
    {"plant_outputs", plant_outputs, METH_VARARGS, "The plant outputs of B cases (plant_step.h)."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_etdrk4", NULL, -1, methods};

PyMODINIT_FUNC PyInit__etdrk4(void) { return PyModule_Create(&module); }
