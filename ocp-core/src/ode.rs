//! Numerical integration of ordinary differential equations `x' = f(t, x)`: the one
//! integrator that the trajectory verifier (re-simulation of the dynamics under the
//! interpolated control) and the robot simulators share.

/// Dormand–Prince RK5(4) with adaptive steps: integrates `x' = f(t, x)` from `t0` to `t1`.
/// Returns the state at `t1` and the number of accepted steps, or `None` if the step size
/// underflows or `f` returns non-finite values.
pub fn rk45(
    mut f: impl FnMut(f64, &[f64], &mut [f64]),
    t0: f64,
    t1: f64,
    x0: &[f64],
    rtol: f64,
    atol: f64,
) -> Option<(Vec<f64>, usize)> {
    const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
    const A: [[f64; 6]; 7] = [
        [0.0; 6],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
        ],
        [
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
        ],
    ];
    const B: [f64; 7] = [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
        0.0,
    ];
    const E: [f64; 7] = [
        71.0 / 57600.0,
        0.0,
        -71.0 / 16695.0,
        71.0 / 1920.0,
        -17253.0 / 339200.0,
        22.0 / 525.0,
        -1.0 / 40.0,
    ];
    let n = x0.len();
    let mut x = x0.to_vec();
    let mut t = t0;
    let span = t1 - t0;
    if span <= 0.0 {
        return Some((x, 0));
    }
    let mut h = span / 100.0;
    let mut k = vec![vec![0.0; n]; 7];
    let mut y = vec![0.0; n];
    let mut steps = 0;
    f(t, &x, &mut k[0]);
    while t < t1 {
        if t + h > t1 {
            h = t1 - t;
        }
        for s in 1..7 {
            for i in 0..n {
                y[i] = x[i] + h * (0..s).map(|j| A[s][j] * k[j][i]).sum::<f64>();
            }
            f(t + C[s] * h, &y, &mut k[s]);
        }
        // y holds the 5th-order solution (FSAL: stage 7 evaluated at it).
        let mut err = 0.0f64;
        for i in 0..n {
            let e = h * (0..7).map(|j| E[j] * k[j][i]).sum::<f64>();
            let sc = atol + rtol * x[i].abs().max(y[i].abs());
            err = err.max((e / sc).abs());
        }
        if !err.is_finite() || y.iter().any(|v| !v.is_finite()) {
            h *= 0.25;
            if h < 1e-14 * span {
                return None;
            }
            continue;
        }
        if err <= 1.0 {
            t += h;
            for i in 0..n {
                x[i] += h * (0..7).map(|j| B[j] * k[j][i]).sum::<f64>();
            }
            let last = k[6].clone();
            k[0] = last;
            steps += 1;
        }
        let factor = if err == 0.0 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        h *= factor;
        // The floor applies to steps still to take: the last, clipped step may be
        // rounding-sized.
        if h < 1e-14 * span && t < t1 {
            return None;
        }
        if steps > 1_000_000 {
            return None;
        }
    }
    Some((x, steps))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk45_integrates_an_oscillator_accurately() {
        let (x, steps) = rk45(
            |_, x, dx| {
                dx[0] = x[1];
                dx[1] = -x[0];
            },
            0.0,
            10.0,
            &[1.0, 0.0],
            1e-10,
            1e-12,
        )
        .unwrap();
        assert!((x[0] - 10f64.cos()).abs() < 1e-8, "{x:?}");
        assert!((x[1] + 10f64.sin()).abs() < 1e-8);
        assert!(steps < 2000);
    }
}
