"""The Lie core from Python: the C++ core's own values (to 1e-15), batches
equal to element-wise calls, identities, independent references (scipy's
rotations and matrix exponential), and argument checking."""
import json

import numpy as np
import pytest

import liegraph
from conftest import run, tool

FUNCTIONS = {
    "so3": ["exp", "exp_quaternion", "log", "hat", "vee", "right_jacobian", "left_jacobian",
            "right_jacobian_inverse", "left_jacobian_inverse",
            "to_quaternion", "from_quaternion"],
    "se3": ["exp", "log", "hat", "vee", "adjoint", "small_adjoint",
            "right_jacobian", "left_jacobian", "right_jacobian_inverse",
            "left_jacobian_inverse", "to_pose", "from_pose"],
    "so2": ["exp", "log"],
    "se2": ["exp", "log", "adjoint", "right_jacobian", "left_jacobian"],
}
# What each function takes (one element): a twist or vector of the group's
# size, or a matrix of the named kind.
TWIST = {"so3": (3,), "se3": (6,), "so2": (), "se2": (3,)}
TAKES = {("so3", "log"): "rotation", ("so3", "vee"): "skew",
         ("so3", "to_quaternion"): "rotation",
         ("so3", "from_quaternion"): "quaternion",
         ("se3", "log"): "motion", ("se3", "vee"): "skew",
         ("se3", "adjoint"): "motion", ("se3", "to_pose"): "motion",
         ("se3", "from_pose"): "pose", ("so2", "log"): "rotation",
         ("se2", "log"): "motion", ("se2", "adjoint"): "motion"}
MATRIX_SHAPE = {("so3", "rotation"): (3, 3), ("so3", "skew"): (3, 3),
                ("se3", "motion"): (4, 4), ("se3", "skew"): (4, 4),
                ("so2", "rotation"): (2, 2), ("se2", "motion"): (3, 3)}

rng = np.random.default_rng(5)


def element_shape(group, name):
    kind = TAKES.get((group, name))
    if kind is None:
        return TWIST[group]
    return {"quaternion": (4,), "pose": (7,)}.get(
        kind, MATRIX_SHAPE.get((group, kind)))


def random_inputs(group, name, n):
    """n valid inputs of the function (rotations, rigid motions, ...)."""
    kind = TAKES.get((group, name))
    twists = rng.uniform(-3, 3, (n,) + TWIST[group])
    if kind in ("rotation", "motion"):
        return getattr(liegraph, group).exp(twists)
    if kind == "skew":
        return getattr(liegraph, group).hat(twists)
    if kind in ("quaternion", "pose"):
        return rng.normal(size=(n,) + element_shape(group, name))
    return twists


def test_values_agree_with_the_cxx_core():
    result = run([tool("liegraph_python_lie_reference")])
    assert result.returncode == 0, result.stderr
    entries = json.loads(result.stdout)
    assert len(entries) > 300
    # Every function of the module has reference values.
    assert {e[0] for e in entries} == {f"{g}.{n}" for g in FUNCTIONS
                                       for n in FUNCTIONS[g]}
    for function, given, expected in entries:
        group, name = function.split(".")
        f = getattr(getattr(liegraph, group), name)
        x = np.array(given).reshape(element_shape(group, name))
        got = np.asarray(f(x)).ravel()
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-15,
                                   err_msg=f"{function}({given})")


@pytest.mark.parametrize("group,name", [(g, n) for g in FUNCTIONS
                                        for n in FUNCTIONS[g]])
def test_a_batch_equals_elementwise_calls(group, name):
    f = getattr(getattr(liegraph, group), name)
    x = random_inputs(group, name, 50)
    batch = f(x)
    assert batch.shape[0] == 50
    for k in range(50):
        np.testing.assert_array_equal(batch[k], f(x[k]))
    # An empty batch keeps the element shape.
    assert f(x[:0]).shape == (0,) + batch.shape[1:]


def test_threads_change_nothing_but_the_speed():
    w = rng.uniform(-3, 3, (100000, 6))
    liegraph.set_num_threads(1)
    try:
        assert liegraph.get_num_threads() == 1
        single = liegraph.se3.right_jacobian(w), liegraph.so3.exp(w[:, 3:])
    finally:
        liegraph.set_num_threads(0)
    threaded = liegraph.se3.right_jacobian(w), liegraph.so3.exp(w[:, 3:])
    for a, b in zip(single, threaded):
        np.testing.assert_array_equal(a, b)
    with pytest.raises(liegraph.InvalidArgumentError, match=">= 0"):
        liegraph.set_num_threads(-1)


def test_the_public_names_are_the_documented_ones():
    for group, names in FUNCTIONS.items():
        module = getattr(liegraph, group)
        public = sorted(n for n in dir(module) if not n.startswith("_"))
        assert public == sorted(names), group


SINGULAR = np.array([[0, 0, 0], [1e-12, 0, 0], [0, 1e-7, 0],
                     [np.pi - 1e-6, 0, 0], [0, 0, np.pi],
                     np.pi * np.array([1, 1, 1]) / np.sqrt(3)])


def test_so3_exp_matches_scipy_and_log_inverts_it():
    Rotation = pytest.importorskip("scipy.spatial.transform").Rotation
    w = np.vstack([SINGULAR, rng.uniform(-3, 3, (200, 3))])
    R = liegraph.so3.exp(w)
    np.testing.assert_allclose(R, Rotation.from_rotvec(w).as_matrix(),
                               atol=2e-15)
    np.testing.assert_allclose(liegraph.so3.exp(liegraph.so3.log(R)), R,
                               atol=1e-14)
    angles = np.linalg.norm(liegraph.so3.log(R), axis=1)
    assert np.all(angles <= np.pi + 1e-15)
    q = liegraph.so3.to_quaternion(R)
    assert np.all(q[:, 3] >= 0)
    q_exp = liegraph.so3.exp_quaternion(w)
    np.testing.assert_allclose(q_exp * np.sign(q_exp[:, 3:] + 1e-300),
                               q * np.sign(q[:, 3:] + 1e-300), atol=1e-15)
    np.testing.assert_allclose(liegraph.so3.from_quaternion(q), R, atol=1e-15)


def test_jacobians_are_inverses_and_the_derivative_of_exp():
    w = np.vstack([SINGULAR[:4], rng.uniform(-2.5, 2.5, (50, 3))])
    Jr = liegraph.so3.right_jacobian(w)
    np.testing.assert_allclose(Jr @ liegraph.so3.right_jacobian_inverse(w),
                               np.broadcast_to(np.eye(3), Jr.shape),
                               atol=1e-12)
    np.testing.assert_allclose(liegraph.so3.left_jacobian(w),
                               liegraph.so3.right_jacobian(-w), atol=1e-15)
    # Central differences: Exp(w + h e_k) ≈ Exp(w) Exp(h Jr e_k).
    h = 1e-5
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        for wi, J in zip(w[4:10], Jr[4:10]):
            inverse = liegraph.so3.exp(wi).T
            d = (liegraph.so3.log(inverse @ liegraph.so3.exp(wi + e)) -
                 liegraph.so3.log(inverse @ liegraph.so3.exp(wi - e))) / (2 * h)
            np.testing.assert_allclose(d, J[:, k], rtol=0, atol=1e-9)


def test_se3_exp_is_the_matrix_exponential_of_hat():
    expm = pytest.importorskip("scipy.linalg").expm
    xi = np.hstack([rng.uniform(-3, 3, (30, 3)),
                    np.vstack([SINGULAR, rng.uniform(-3, 3, (24, 3))])])
    T = liegraph.se3.exp(xi)
    for x, t in zip(xi, T):
        np.testing.assert_allclose(t, expm(liegraph.se3.hat(x)), atol=1e-12)
    np.testing.assert_allclose(liegraph.se3.exp(liegraph.se3.log(T)), T,
                               atol=1e-12)
    np.testing.assert_allclose(liegraph.se3.vee(liegraph.se3.hat(xi)), xi,
                               atol=0)
    np.testing.assert_allclose(liegraph.se3.from_pose(liegraph.se3.to_pose(T)),
                               T, atol=1e-15)


def test_the_adjoint_moves_twists_between_frames():
    g = liegraph.se3.exp(rng.uniform(-2, 2, 6))
    xi = rng.uniform(-1, 1, 6)
    np.testing.assert_allclose(
        g @ liegraph.se3.exp(xi) @ np.linalg.inv(g),
        liegraph.se3.exp(liegraph.se3.adjoint(g) @ xi), atol=1e-12)


def test_planar_maps():
    theta = np.array([0, 1e-12, np.pi - 1e-9, np.pi, -2.0])
    np.testing.assert_allclose(liegraph.so2.log(liegraph.so2.exp(theta)),
                               theta, atol=1e-15)
    xi = rng.uniform(-3, 3, (20, 3))
    expm = pytest.importorskip("scipy.linalg").expm
    for x, t in zip(xi, liegraph.se2.exp(xi)):
        X = np.array([[0, -x[2], x[0]], [x[2], 0, x[1]], [0, 0, 0]])
        np.testing.assert_allclose(t, expm(X), atol=1e-12)


def test_the_se3_type():
    a = liegraph.SE3.exp(rng.uniform(-2, 2, 6))
    b = liegraph.SE3(liegraph.se3.exp(rng.uniform(-2, 2, 6)))
    np.testing.assert_allclose((a * b).matrix(), a.matrix() @ b.matrix(),
                               atol=1e-14)
    np.testing.assert_allclose((a * a.inverse()).matrix(), np.eye(4),
                               atol=1e-14)
    points = rng.normal(size=(10, 3))
    np.testing.assert_allclose(
        a.act(points), points @ a.rotation().T + a.translation(), atol=1e-14)
    np.testing.assert_array_equal(a.act(points[0]), a.act(points)[0])
    c = liegraph.SE3(a.pose())
    np.testing.assert_allclose(c.matrix(), a.matrix(), atol=1e-15)
    assert a.quaternion()[3] >= 0
    np.testing.assert_allclose(liegraph.SE3.exp(a.log()).matrix(), a.matrix(),
                               atol=1e-13)
    import pickle
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(a)).pose(),
                                  a.pose())
    assert repr(liegraph.SE3()) == "SE3([0, 0, 0, 0, 0, 0, 1])"


def test_wrong_shapes_raise_value_error_naming_the_argument():
    with pytest.raises(ValueError, match=r"so3.exp: w must have shape \(3,\) "
                       r"or \(N, 3\) \(got \(4,\)\)"):
        liegraph.so3.exp([1, 2, 3, 4])
    with pytest.raises(ValueError, match=r"se3.log: T must have shape"):
        liegraph.se3.log(np.eye(3))
    with pytest.raises(ValueError, match="not a rigid motion"):
        liegraph.SE3(2 * np.eye(4))
    with pytest.raises(ValueError, match=r"SE3: x must have shape \(4, 4\) "
                       r"or \(7,\).*\(got \(6,\)\)"):
        liegraph.SE3(np.zeros(6))
    with pytest.raises(ValueError, match="quaternion of norm >= 1e-12"):
        liegraph.SE3(np.zeros(7))
    with pytest.raises(ValueError, match="last row"):
        bad = np.eye(4)
        bad[3, 0] = 1
        liegraph.SE3(bad)


def test_not_a_number_in_is_not_a_number_out():
    for group, name in [(g, n) for g in FUNCTIONS for n in FUNCTIONS[g]]:
        f = getattr(getattr(liegraph, group), name)
        x = random_inputs(group, name, 3)
        x[1] = np.nan
        out = f(x)
        assert np.all(np.isnan(out[1])), f"{group}.{name}"
        assert np.all(np.isfinite(out[[0, 2]])), f"{group}.{name}"


def test_wrong_dtypes_raise_type_error_naming_the_argument():
    with pytest.raises(TypeError, match=r"so3.exp: w must be an array of "
                       r"numbers \(got dtype <U1\)"):
        liegraph.so3.exp(["a", "b", "c"])
    with pytest.raises(TypeError, match="se3.exp: xi must be an array of "
                       "numbers"):
        liegraph.se3.exp(np.zeros(6, dtype=complex))
    with pytest.raises(TypeError, match="so3.log: R must be an array"):
        liegraph.so3.log(object())
    # Integers are numbers.
    np.testing.assert_array_equal(liegraph.so3.exp([0, 0, 0]), np.eye(3))
