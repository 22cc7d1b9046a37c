"""Times statsmodels' Granger tests and Clarabel's and OSQP's Python interfaces
on the data and QP that `export-peers` wrote (see run.sh). Prints medians."""

import json
import statistics
import sys
import time
import warnings

import numpy as np


def median_time(run, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def granger(inputs):
    from statsmodels.tsa.stattools import grangercausalitytests

    data = np.genfromtxt(inputs["granger_data"], delimiter=",", names=True)
    u = [data["u1"], data["u2"]]
    ds = [data["ds_y1"], data["ds_y2"]]
    # grangercausalitytests tests whether column 2 Granger-causes column 1.
    pairs = [np.column_stack([ds[i], u[j]]) for i in range(2) for j in range(2)]

    def run():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for x in pairs:
                grangercausalitytests(x, maxlag=20)

    seconds = median_time(run, 5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = grangercausalitytests(pairs[2], maxlag=20)
    f, p = result[20][0]["ssr_ftest"][:2]
    print(f"statsmodels grangercausalitytests(maxlag=20), 4 pairs: {seconds * 1e3:.1f} ms "
          f"(median of 5); ds_y2 on u1 at lag 20: F = {f:.6g}, p = {p:.6g}")


def qp(inputs):
    import clarabel
    import osqp
    from scipy import sparse

    n = inputs["size"]
    h = np.array(inputs["hessian"])
    gradients = [np.array(g) for g in inputs["gradients"]]
    lower, upper = np.array(inputs["lower"]), np.array(inputs["upper"])
    rust = [np.array(x) for x in inputs["rust_solutions"]]
    p_upper = sparse.triu(sparse.csc_matrix(h)).tocsc()
    a = sparse.vstack([sparse.identity(n), -sparse.identity(n)]).tocsc()
    b = np.concatenate([upper, -lower])

    def clarabel_solve(g):
        settings = clarabel.DefaultSettings()
        settings.verbose = False
        solver = clarabel.DefaultSolver(p_upper, g, a, b, [clarabel.NonnegativeConeT(2 * n)],
                                        settings)
        return np.array(solver.solve().x)

    def osqp_solve(g):
        solver = osqp.OSQP()
        solver.setup(P=p_upper, q=g, A=sparse.identity(n, format="csc"), l=lower, u=upper,
                     verbose=False, eps_abs=1e-8, eps_rel=1e-8, polish=True)
        return solver.solve().x

    osqp_warm = osqp.OSQP()
    osqp_warm.setup(P=p_upper, q=gradients[0], A=sparse.identity(n, format="csc"), l=lower,
                    u=upper, verbose=False, eps_abs=1e-8, eps_rel=1e-8, polish=True)

    def osqp_update(g):
        osqp_warm.update(q=g)
        return osqp_warm.solve().x

    for name, solve in [("clarabel (python, new solver per QP)", clarabel_solve),
                        ("osqp (python, new solver per QP, eps 1e-8)", osqp_solve),
                        ("osqp (python, update q + solve, eps 1e-8)", osqp_update)]:
        error = max(np.max(np.abs(solve(g) - x)) for g, x in zip(gradients, rust))
        per_qp = []
        for _ in range(5):
            start = time.perf_counter()
            for g in gradients:
                solve(g)
            per_qp.append((time.perf_counter() - start) / len(gradients))
        print(f"{name}: {statistics.median(per_qp) * 1e6:.1f} µs per QP (median of 5 passes "
              f"over {len(gradients)} QPs); max |x − x_rust| = {error:.1e}")


def main():
    with open(sys.argv[1]) as f:
        inputs = json.load(f)
    import clarabel, osqp, statsmodels  # noqa: E401
    print(f"statsmodels {statsmodels.__version__}, clarabel {clarabel.__version__}, "
          f"osqp {osqp.__version__}, numpy {np.__version__}")
    granger(inputs)
    qp(inputs)


if __name__ == "__main__":
    main()
