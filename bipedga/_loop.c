/* Every episode's step loop, in C: evaluation, recording, replay, video/GUI and disturbances
 * (episode.evaluate calls nothing else), so a physics or sensing change is made here once.
 *
 * Why C: a step of a Python loop is ~40 us of physics and ~20 us of Python around it (three
 * PyBullet queries that build tuples, two tiny matrix products, a dozen numpy calls). Here the
 * queries go straight to PyBullet's C API (exported by the pybullet module itself), one state
 * request serves joints, waist and feet. Recording writes into an array Python hands in; a video
 * or the GUI gets control after each step through a callback; neither costs a plain evaluation
 * anything.
 *
 * Bit for bit the Python loop it replaced (kept as the oracle in bipedga/reference.py), by construction:
 * - PyBullet: the same commands with the same arguments as pybullet.c's setJointMotorControlArray
 *   (VELOCITY_CONTROL: desired velocity, kd 1.0, maximum force), applyExternalForce, stepSimulation,
 *   getJointStates / getBasePositionAndOrientation / getLinkStates (b3RequestActualStateCommandInit,
 *   its arrays read in place at the joints' q/u indices and the feet's link indices,
 *   no flags, which only copies state out) and getContactPoints(bodyA, bodyB).
 * - The network: reference.ordered_dot's sums in its order, and the C library's scalar tanh,
 *   which Network.step calls through math.tanh (no BLAS, no numpy SIMD tanh: both differ in
 *   the last bit between CPUs, so results would depend on the machine).
 * - Scalar arithmetic: one IEEE double operation per Python operation, left to right; built
 *   with -ffp-contract=off so no multiply-add is fused.
 * tests/test_loop.py checks the two against each other on every architecture, recorded and disturbed.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <dlfcn.h>
#include <math.h>
#include <string.h>

/* ---- the parts of PyBullet's C API used here (PhysicsClientC_API.h, SharedMemoryPublic.h) ---- */
typedef void *b3Handle; /* b3PhysicsClientHandle, b3SharedMemoryCommandHandle, b3SharedMemoryStatusHandle */

struct b3ContactPointData {
    int m_contactFlags;
    int m_bodyUniqueIdA;
    int m_bodyUniqueIdB;
    int m_linkIndexA;
    int m_linkIndexB;
    double m_positionOnAInWS[3];
    double m_positionOnBInWS[3];
    double m_contactNormalOnBInWS[3];
    double m_contactDistance;
    double m_normalForce;
    double m_linearFrictionForce1;
    double m_linearFrictionForce2;
    double m_linearFrictionDirection1[3];
    double m_linearFrictionDirection2[3];
};

struct b3ContactInformation {
    int m_numContactPoints;
    struct b3ContactPointData *m_contactPointData;
};

/* Status codes (EnumSharedMemoryServerStatus) and control mode of pybullet 3.2.x. */
enum {
    CMD_ACTUAL_STATE_UPDATE_COMPLETED = 21,
    CMD_STEP_FORWARD_SIMULATION_COMPLETED = 26,
    CMD_CONTACT_POINT_INFORMATION_COMPLETED = 39,
    CONTROL_MODE_VELOCITY = 0,
};

static struct {
    b3Handle (*submit)(b3Handle, b3Handle);
    int (*status_type)(b3Handle);
    b3Handle (*control_init)(b3Handle, int, int);
    int (*set_velocity)(b3Handle, int, double);
    int (*set_kd)(b3Handle, int, double);
    int (*set_max_force)(b3Handle, int, double);
    b3Handle (*step_init)(b3Handle);
    b3Handle (*state_init)(b3Handle, int);
    int (*actual_state)(b3Handle, int *, int *, int *, int *, const double **, const double **, const double **,
                        const double **, const double **, const double **, const double **, const double **);
    b3Handle (*contact_init)(b3Handle);
    void (*contact_body_a)(b3Handle, int);
    void (*contact_body_b)(b3Handle, int);
    void (*contact_info)(b3Handle, struct b3ContactInformation *);
    int (*num_joints)(b3Handle, int);
    b3Handle (*force_init)(b3Handle);
    void (*force)(b3Handle, int, int, const double *, const double *, int);
    int bound;
} api;

static PyObject *bind(PyObject *self, PyObject *args)
{
    const char *path;
    if (!PyArg_ParseTuple(args, "s", &path))
        return NULL;
    void *lib = dlopen(path, RTLD_NOW | RTLD_NOLOAD);
    if (lib == NULL) {
        PyErr_Format(PyExc_RuntimeError, "pybullet's library %s is not loaded", path);
        return NULL;
    }
#define SYM(field, name)                                                                  \
    do {                                                                                  \
        *(void **)(&api.field) = dlsym(lib, name);                                        \
        if (api.field == NULL) {                                                          \
            PyErr_Format(PyExc_RuntimeError, "pybullet's library has no %s", name);      \
            return NULL;                                                                  \
        }                                                                                 \
    } while (0)
    SYM(submit, "b3SubmitClientCommandAndWaitStatus");
    SYM(status_type, "b3GetStatusType");
    SYM(control_init, "b3JointControlCommandInit2");
    SYM(set_velocity, "b3JointControlSetDesiredVelocity");
    SYM(set_kd, "b3JointControlSetKd");
    SYM(set_max_force, "b3JointControlSetMaximumForce");
    SYM(step_init, "b3InitStepSimulationCommand");
    SYM(state_init, "b3RequestActualStateCommandInit");
    SYM(actual_state, "b3GetStatusActualState2");
    SYM(contact_init, "b3InitRequestContactPointInformation");
    SYM(contact_body_a, "b3SetContactFilterBodyA");
    SYM(contact_body_b, "b3SetContactFilterBodyB");
    SYM(contact_info, "b3GetContactPointInformation");
    SYM(num_joints, "b3GetNumJoints");
    SYM(force_init, "b3ApplyExternalForceCommandInit");
    SYM(force, "b3ApplyExternalForce");
#undef SYM
    /* dlopen(RTLD_NOLOAD) took a reference; the library stays loaded for the process anyway. */
    api.bound = 1;
    Py_RETURN_NONE;
}

static PyObject *num_joints(PyObject *self, PyObject *args)
{
    unsigned long long client;
    int body;
    if (!PyArg_ParseTuple(args, "Ki", &client, &body))
        return NULL;
    if (!api.bound) {
        PyErr_SetString(PyExc_RuntimeError, "bind() first");
        return NULL;
    }
    return PyLong_FromLong(api.num_joints((b3Handle)(uintptr_t)client, body));
}

/* ---- the loop ---- */
enum { COMPLETED, FALL, TWIST, AIRBORNE, UNSTABLE }; /* episode.STOP_REASONS order */
enum { ARCH_LEGS, ARCH_GLOBAL, ARCH_BOTH_SIDES, ARCH_MONOLITHIC }; /* how inputs are filled */

#define MAX_NETS 2
#define MAX_Z 32
#define MAX_H 8
/* A recorded step's row: the columns of episode.TRAJECTORY_FIELDS in order, then the hidden outputs. */
#define RECORD_FIELDS 41

typedef struct {
    b3Handle sm;
    int body, ground;
    int positions[6], dofs[6], feet[2]; /* the joints' indices in the state's q and u vectors; the feet's link indices */
    int need_feet;
    int feet_merged;    /* a merged leg: the foot's centre lies foot_offset along the link's z from its centre of mass */
    double foot_offset;
    double touch_tolerance; /* a contact point further apart than this is not a touch */
    /* after a read */
    double angles[6], velocities[6], pos[3], orn[4], feet_pos[2][3];
    int contact[2];
} Robot;

static int read_state(Robot *r)
{
    b3Handle status = api.submit(r->sm, api.state_init(r->sm, r->body));
    if (api.status_type(status) != CMD_ACTUAL_STATE_UPDATE_COMPLETED)
        return 0;
    /* The state's own arrays, read in place: b3GetJointState and b3GetLinkState would copy the same
     * doubles out of them, but each joint's call first copies its b3JointInfo (two 1 kB name buffers)
     * to find its q and u index, six times a step; the indices are fixed for the episode. */
    int body, n_links, n_q, n_u;
    const double *inertial, *q, *qdot, *reaction, *link_inertial, *motor, *links, *link_velocities;
    api.actual_state(status, &body, &n_links, &n_q, &n_u, &inertial, &q, &qdot, &reaction, &link_inertial, &motor, &links,
                     &link_velocities);
    if (body != r->body || q == NULL || qdot == NULL || links == NULL)
        return 0;
    for (int i = 0; i < 3; i++)
        r->pos[i] = q[i];
    for (int i = 0; i < 4; i++)
        r->orn[i] = q[3 + i];
    for (int j = 0; j < 6; j++) {
        if (r->positions[j] >= n_q || r->dofs[j] >= n_u)
            return 0;
        r->angles[j] = q[r->positions[j]];
        r->velocities[j] = qdot[r->dofs[j]];
    }
    if (r->need_feet) {
        for (int k = 0; k < 2; k++) {
            if (r->feet[k] < 0 || r->feet[k] >= n_links)
                return 0;
            /* getLinkState's first two: the centre of mass, double (the link frame's are floats) */
            const double *p = links + 7 * r->feet[k], *o = p + 3;
            double *f = r->feet_pos[k];
            if (r->feet_merged) {
                /* sim.World.foot_positions: p + R(q) (0, 0, d), the same operations in the same order */
                double x = o[0], y = o[1], z = o[2], w = o[3], d = r->foot_offset;
                f[0] = p[0] + 2.0 * (x * z + w * y) * d;
                f[1] = p[1] + 2.0 * (y * z - w * x) * d;
                f[2] = p[2] + (1.0 - 2.0 * (x * x + y * y)) * d;
            } else {
                for (int i = 0; i < 3; i++)
                    f[i] = p[i]; /* a separate foot's centre of mass is its centre */
            }
        }
    }
    b3Handle cmd = api.contact_init(r->sm);
    api.contact_body_a(cmd, r->body);
    api.contact_body_b(cmd, r->ground);
    status = api.submit(r->sm, cmd);
    if (api.status_type(status) != CMD_CONTACT_POINT_INFORMATION_COMPLETED)
        return 0;
    struct b3ContactInformation ci;
    api.contact_info(r->sm, &ci);
    r->contact[0] = r->contact[1] = 0;
    for (int i = 0; i < ci.m_numContactPoints; i++) {
        if (ci.m_contactPointData[i].m_contactDistance > r->touch_tolerance)
            continue;
        int link = ci.m_contactPointData[i].m_linkIndexA;
        if (link == r->feet[0])
            r->contact[0] = 1;
        else if (link == r->feet[1])
            r->contact[1] = 1;
    }
    return 1;
}

static double yaw_of(const double q[4])
{
    double x = q[0], y = q[1], z = q[2], w = q[3];
    return atan2(2.0 * (w * z - x * y), 1.0 - 2.0 * (x * x + z * z));
}

/* C = A @ B for C-contiguous (m, k) and (k, p), summed over k in order (reference.ordered_dot):
 * one rounding per multiply and per add, so every IEEE machine gives the same bits. */
static void matmul(const double *a, const double *b, double *c, int m, int k, int p)
{
    for (int i = 0; i < m; i++)
        for (int j = 0; j < p; j++) {
            double acc = a[i * k] * b[j];
            for (int l = 1; l < k; l++)
                acc += a[i * k + l] * b[l * p + j];
            c[i * p + j] = acc;
        }
}

/* The C library's scalar tanh, as reference._tanh_into calls it through Python's math.tanh. */
static void vtanh(const double *in, double *out, int n)
{
    for (int i = 0; i < n; i++)
        out[i] = tanh(in[i]);
}

/* A contiguous float64 buffer of n values (n < 0: any multiple of -n); None gives an empty view
 * when optional. Returns the number of values, or -1 with an exception set. */
static Py_ssize_t buffer(PyObject *obj, Py_buffer *view, Py_ssize_t n, const char *name, int writable, int optional)
{
    view->obj = NULL;
    view->buf = NULL;
    if (optional && obj == Py_None)
        return 0;
    if (PyObject_GetBuffer(obj, view, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0)) < 0) {
        view->obj = NULL;
        return -1;
    }
    Py_ssize_t got = view->len / 8;
    if (view->itemsize != 8 || strcmp(view->format, "d") != 0 || (n >= 0 ? got != n : got % -n != 0)) {
        PyErr_Format(PyExc_ValueError, "%s must be %s%zd contiguous float64 values", name, n >= 0 ? "" : "a multiple of ",
                     n >= 0 ? n : -n);
        PyBuffer_Release(view);
        view->obj = NULL;
        return -1;
    }
    return got;
}

/* run(client, body, ground, positions, dofs, feet, arch, n_nets, n_inputs, n_hidden, cross,
 *     w_hidden, w_output, initial_targets, initial_motor, sense_gain, sense_offset, motor_gain, motor_offset,
 *     kp, max_torque, min_z, max_yaw, n_steps, n_initial, airborne_from, need_feet,
 *     position_input_scale, touch_tolerance, feet_merged, foot_offset, time_step,
 *     record, noise, pushes, on_step, world_frame, mirrored_heading)
 * -> (steps_run, stop_reason, x0, x_end, (foot0_x left, right), (foot_x left, right))
 *
 * The one step loop of every episode (episode.evaluate); the optional parts cost nothing when None:
 * - record: a writable float64 (n_steps, RECORD_FIELDS + hidden neurons) array; row t gets the state
 *   after step t (episode.TRAJECTORY_FIELDS' columns in order, then the hidden outputs).
 * - noise: (n_steps - n_initial, 6) float64, added to the scaled joint-angle sensors of the steps the
 *   networks drive (drawn beforehand in Python, so the generator's stream is the Python loop's).
 * - pushes: (k, 4) float64 rows (step, fx, fy, fz) in increasing step: the force on the waist's centre
 *   of mass during that step (pybullet.applyExternalForce in world_frame, as sim.World.apply_push).
 * - on_step: called as on_step(t, position, orientation, angles, velocities, contact) after each step's
 *   read, with the interpreter held; the loop runs without it otherwise. An exception ends the episode.
 * Feet are read only with need_feet (global sensing, a feet fitness, recording); otherwise their entries are nan. */
static PyObject *run(PyObject *self, PyObject *args)
{
    unsigned long long client;
    int body, ground, arch, n_nets, n_in, h, cross, n_steps, n_initial, airborne_from, need_feet, feet_merged, world_frame,
        mirrored_heading;
    int positions[6], dofs[6], feet[2];
    PyObject *o_wh, *o_wo, *o_init, *o_motor0, *o_sg, *o_so, *o_mg, *o_mo, *o_rec, *o_noise, *o_push, *on_step;
    double kp, tau, min_z, max_yaw, pos_scale, touch_tol, foot_offset, dt;
    if (!PyArg_ParseTuple(args, "Kii(iiiiii)(iiiiii)(ii)iiiipOOOOOOOOddddiiipddpddOOOOip", &client, &body, &ground,
                          &positions[0], &positions[1], &positions[2], &positions[3], &positions[4], &positions[5],
                          &dofs[0], &dofs[1], &dofs[2], &dofs[3], &dofs[4], &dofs[5], &feet[0], &feet[1],
                          &arch, &n_nets, &n_in, &h, &cross, &o_wh, &o_wo, &o_init, &o_motor0, &o_sg, &o_so, &o_mg, &o_mo,
                          &kp, &tau, &min_z, &max_yaw, &n_steps, &n_initial, &airborne_from, &need_feet,
                          &pos_scale, &touch_tol, &feet_merged, &foot_offset, &dt, &o_rec, &o_noise, &o_push, &on_step,
                          &world_frame, &mirrored_heading))
        return NULL;
    if (!api.bound) {
        PyErr_SetString(PyExc_RuntimeError, "bind() first");
        return NULL;
    }
    int n_z = n_in + 1 + h * (cross ? 2 : 1), n_out = 6 / n_nets;
    if (n_nets < 1 || n_nets > MAX_NETS || h < 1 || h > MAX_H || n_z > MAX_Z || 6 % n_nets || n_steps < 0) {
        PyErr_SetString(PyExc_ValueError, "architecture out of the compiled loop's range");
        return NULL;
    }
    if (on_step != Py_None && !PyCallable_Check(on_step)) {
        PyErr_SetString(PyExc_TypeError, "on_step must be callable or None");
        return NULL;
    }
    int width = RECORD_FIELDS + n_nets * h;
    Py_ssize_t n_noise = n_steps > n_initial ? n_steps - n_initial : 0;
    enum { N_BUF = 11 };
    Py_buffer views[N_BUF];
    PyObject *objs[N_BUF] = {o_wh, o_wo, o_init, o_motor0, o_sg, o_so, o_mg, o_mo, o_rec, o_noise, o_push};
    Py_ssize_t sizes[N_BUF] = {(Py_ssize_t)n_z * h, (Py_ssize_t)(h + 1) * n_out, 6, 6, 6, 6, 6, 6,
                               (Py_ssize_t)n_steps * width, n_noise * 6, -4};
    const char *names[N_BUF] = {"w_hidden", "w_output", "initial_targets", "initial_motor", "sense_gain", "sense_offset",
                                "motor_gain", "motor_offset", "record", "noise", "pushes"};
    Py_ssize_t counts[N_BUF];
    int got = 0;
    for (; got < N_BUF; got++)
        if ((counts[got] = buffer(objs[got], &views[got], sizes[got], names[got], got == 8, got >= 8)) < 0)
            break;
    if (got < N_BUF) {
        for (int i = 0; i < got; i++)
            if (views[i].obj != NULL)
                PyBuffer_Release(&views[i]);
        return NULL;
    }
    double *w_hidden = views[0].buf, *w_output = views[1].buf, *initial = views[2].buf, *motor0 = views[3].buf;
    double *sg = views[4].buf, *so = views[5].buf, *mg = views[6].buf, *mo = views[7].buf;
    double *rec = views[8].buf;
    const double *noise = views[9].buf, *push = views[10].buf;
    Py_ssize_t n_push = counts[10] / 4, ip = 0;

    Robot r = {.sm = (b3Handle)(uintptr_t)client, .body = body, .ground = ground, .need_feet = need_feet || rec != NULL,
               .touch_tolerance = touch_tol, .feet_merged = feet_merged, .foot_offset = foot_offset};
    memcpy(r.positions, positions, sizeof positions);
    memcpy(r.dofs, dofs, sizeof dofs);
    memcpy(r.feet, feet, sizeof feet);
    for (int k = 0; k < 2; k++)
        r.feet_pos[k][0] = r.feet_pos[k][1] = r.feet_pos[k][2] = NAN;

    /* Network.step's buffers: z = [inputs, 1, own hidden, (other leg's hidden)] per net, zh = [hidden, 1]. */
    double z[MAX_NETS][MAX_Z] = {{0}}, zh[MAX_NETS][MAX_H + 1] = {{0}}, act[MAX_NETS][MAX_H], out[6];
    for (int i = 0; i < n_nets; i++) {
        z[i][n_in] = 1.0;
        zh[i][h] = 1.0;
    }
    double zc[MAX_NETS * MAX_Z], zhc[MAX_NETS * (MAX_H + 1)], actc[MAX_NETS * MAX_H];

    int ok = 1, callback_failed = 0, reason = COMPLETED, t = 0;
    double x0, yaw0, yaw, feet0[2], scaled[6], touch[2], targets[6], velocity[6];
    const double *tgt, *motor = motor0;
    PyThreadState *ts = PyEval_SaveThread(); /* the loop touches no Python object, except to call on_step */
    ok = read_state(&r);
    x0 = r.pos[0];
    yaw0 = yaw_of(r.orn);
    yaw = yaw0;
    feet0[0] = r.feet_pos[0][0];
    feet0[1] = r.feet_pos[1][0];
    for (t = 0; ok && t < n_steps; t++) {
        if (t < n_initial) {
            tgt = initial;
        } else {
            for (int j = 0; j < 6; j++) {
                scaled[j] = r.angles[j] * sg[j];
                scaled[j] += so[j];
            }
            if (noise != NULL)
                for (int j = 0; j < 6; j++)
                    scaled[j] = scaled[j] + noise[(Py_ssize_t)(t - n_initial) * 6 + j];
            touch[0] = r.contact[0] ? 1.0 : -1.0;
            touch[1] = r.contact[1] ? 1.0 : -1.0;
            /* InputBuffer.fill */
            if (arch == ARCH_MONOLITHIC) {
                for (int j = 0; j < 6; j++)
                    z[0][j] = scaled[j];
                z[0][6] = touch[0];
                z[0][7] = touch[1];
            } else {
                for (int i = 0; i < 2; i++) {
                    for (int j = 0; j < 3; j++)
                        z[i][j] = scaled[3 * i + j];
                    z[i][3] = touch[i];
                }
                if (arch == ARCH_GLOBAL) {
                    double d = yaw - yaw0, wo[2];
                    if (mirrored_heading) { /* signed, + toward the net's own side: left is net 0 and +yaw */
                        double c = d < -max_yaw ? -max_yaw : d; /* Python's min(max(d, -max_yaw), max_yaw) */
                        c = max_yaw < c ? max_yaw : c;
                        wo[0] = c;
                        wo[1] = -c;
                    } else {
                        double a = fabs(d);
                        wo[0] = wo[1] = max_yaw < a ? max_yaw : a; /* Python's min(|d|, max_yaw) */
                    }
                    double wp = r.pos[0] - x0;
                    wp *= pos_scale;
                    for (int i = 0; i < 2; i++) {
                        double fp = r.feet_pos[i][0] - feet0[i];
                        z[i][4] = wo[i];
                        z[i][5] = wp;
                        z[i][6] = fp * pos_scale;
                    }
                } else if (arch == ARCH_BOTH_SIDES) {
                    for (int j = 0; j < 4; j++) {
                        z[0][4 + j] = z[1][j];
                        z[1][4 + j] = z[0][j];
                    }
                }
            }
            /* Network.step */
            for (int i = 0; i < n_nets; i++) {
                for (int j = 0; j < h; j++) {
                    z[i][n_in + 1 + j] = zh[i][j];
                    if (cross)
                        z[i][n_in + 1 + h + j] = zh[n_nets - 1 - i][j];
                }
                memcpy(zc + i * n_z, z[i], n_z * sizeof(double));
            }
            matmul(zc, w_hidden, actc, n_nets, n_z, h);
            for (int i = 0; i < n_nets; i++) {
                memcpy(act[i], actc + i * h, h * sizeof(double));
                vtanh(act[i], zh[i], h);
                memcpy(zhc + i * (h + 1), zh[i], (h + 1) * sizeof(double));
            }
            matmul(zhc, w_output, out, n_nets, h + 1, n_out);
            vtanh(out, out, 6);
            motor = out;
            for (int j = 0; j < 6; j++) {
                targets[j] = out[j] * mg[j];
                targets[j] += mo[j];
            }
            tgt = targets;
        }
        for (int j = 0; j < 6; j++) {
            velocity[j] = tgt[j] - r.angles[j];
            velocity[j] *= kp;
        }
        b3Handle cmd = api.control_init(r.sm, r.body, CONTROL_MODE_VELOCITY);
        for (int j = 0; j < 6; j++) {
            api.set_velocity(cmd, r.dofs[j], velocity[j]);
            api.set_kd(cmd, r.dofs[j], 1.0);
            api.set_max_force(cmd, r.dofs[j], tau);
        }
        api.submit(r.sm, cmd);
        while (ip < n_push && push[4 * ip] < t)
            ip++;
        if (ip < n_push && push[4 * ip] == t) {
            /* World.apply_push: at the waist's centre of mass, which has not moved since the last read */
            cmd = api.force_init(r.sm);
            api.force(cmd, r.body, -1, push + 4 * ip + 1, r.pos, world_frame);
            api.submit(r.sm, cmd);
        }
        if (api.status_type(api.submit(r.sm, api.step_init(r.sm))) != CMD_STEP_FORWARD_SIMULATION_COMPLETED) {
            ok = 0;
            break;
        }
        if (!(ok = read_state(&r)))
            break;
        yaw = yaw_of(r.orn);
        if (on_step != Py_None) {
            PyEval_RestoreThread(ts);
            PyObject *res = PyObject_CallFunction(on_step, "i(ddd)(dddd)(dddddd)(dddddd)(OO)", t, r.pos[0], r.pos[1], r.pos[2],
                                                  r.orn[0], r.orn[1], r.orn[2], r.orn[3], r.angles[0], r.angles[1],
                                                  r.angles[2], r.angles[3], r.angles[4], r.angles[5], r.velocities[0],
                                                  r.velocities[1], r.velocities[2], r.velocities[3], r.velocities[4],
                                                  r.velocities[5], r.contact[0] ? Py_True : Py_False,
                                                  r.contact[1] ? Py_True : Py_False);
            callback_failed = res == NULL;
            Py_XDECREF(res);
            ts = PyEval_SaveThread();
            if (callback_failed)
                break;
        }
        if (rec != NULL) {
            double *row = rec + (Py_ssize_t)t * width;
            row[0] = (double)(t + 1) * dt;
            memcpy(row + 1, r.pos, 3 * sizeof(double));
            memcpy(row + 4, r.orn, 4 * sizeof(double));
            row[8] = yaw;
            memcpy(row + 9, r.angles, 6 * sizeof(double));
            memcpy(row + 15, r.velocities, 6 * sizeof(double));
            memcpy(row + 21, tgt, 6 * sizeof(double));
            memcpy(row + 27, motor, 6 * sizeof(double));
            row[33] = r.contact[0];
            row[34] = r.contact[1];
            memcpy(row + 35, r.feet_pos, 6 * sizeof(double));
            for (int i = 0; i < n_nets; i++)
                memcpy(row + RECORD_FIELDS + i * h, zh[i], h * sizeof(double));
        }

        double px = r.pos[0], py = r.pos[1], pz = r.pos[2];
        if (!(isfinite(pz) && isfinite(px) && isfinite(py)) || fabs(pz) > 1e3 || fabs(px) > 1e4 || fabs(py) > 1e4) {
            reason = UNSTABLE;
            break;
        }
        if (pz < min_z) {
            reason = FALL;
            break;
        }
        if (fabs(yaw - yaw0) > max_yaw) {
            reason = TWIST;
            break;
        }
        if (t >= airborne_from && !(r.contact[0] || r.contact[1])) {
            reason = AIRBORNE;
            break;
        }
    }
    PyEval_RestoreThread(ts);
    for (int i = 0; i < N_BUF; i++)
        if (views[i].obj != NULL)
            PyBuffer_Release(&views[i]);
    if (callback_failed)
        return NULL;
    if (!ok) {
        PyErr_Format(PyExc_RuntimeError, "a PyBullet command failed at step %d", t);
        return NULL;
    }
    int steps_run = n_steps > 0 ? (t < n_steps ? t + 1 : n_steps) : 0;
    return Py_BuildValue("iidd(dd)(dd)", steps_run, reason, x0, r.pos[0], feet0[0], feet0[1], r.feet_pos[0][0],
                         r.feet_pos[1][0]);
}

static PyMethodDef methods[] = {
    {"bind", bind, METH_VARARGS, "bind(pybullet_library_path)"},
    {"num_joints", num_joints, METH_VARARGS, "num_joints(client_handle, body): b3GetNumJoints, to check a handle"},
    {"run", run, METH_VARARGS, "One episode's step loop; see the comment above run() in _loop.c."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_loop", "Every episode's step loop, compiled.", -1, methods};

/* The conventions the Python side shares with this file, exported so that bipedga.native can check
   them when it loads the module instead of trusting that both sides were edited together. */
PyMODINIT_FUNC PyInit__loop(void)
{
    PyObject *m = PyModule_Create(&module);
    if (m == NULL)
        return NULL;
    if (PyModule_AddObject(m, "STOP_REASONS", Py_BuildValue("(sssss)", "completed", "fall", "twist", "airborne", "unstable")) < 0
        || PyModule_AddIntConstant(m, "RECORD_FIELDS", RECORD_FIELDS) < 0
        || PyModule_AddObject(m, "INPUT_LAYOUTS", Py_BuildValue("{sisisisi}", "legs", ARCH_LEGS, "global", ARCH_GLOBAL,
                                                                "both_sides", ARCH_BOTH_SIDES, "monolithic", ARCH_MONOLITHIC)) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
