//! Input shapers of Chapters 3-4 against the thesis's numbers and the linear oscillator.

use robotics::shaping::{
    compensate, design_si, impulse_response, recover_motion_length, shape_path, ztd_scales, Shaper,
    ShapingMode, SiSettings,
};
use std::f64::consts::PI;

/// Unit-step response of `ω₀²/(s² + 2Dω₀s + ω₀²)`, closed form.
fn step_response(t: f64, f: f64, zeta: f64) -> f64 {
    if t < 0.0 {
        return 0.0;
    }
    let w0 = 2.0 * PI * f;
    let s = (1.0 - zeta * zeta).sqrt();
    let wd = w0 * s;
    1.0 - (-zeta * w0 * t).exp() * ((wd * t).cos() + zeta / s * (wd * t).sin())
}

/// Largest |y - 1| after `t0` of the shaped step, over two seconds.
fn residual_after(sh: &Shaper, f: f64, zeta: f64, t0: f64) -> f64 {
    (0..2000)
        .map(|k| t0 + k as f64 * 1e-3)
        .map(|t| (sh.apply(|x| step_response(x, f, zeta), t) - 1.0).abs())
        .fold(0.0, f64::max)
}

#[test]
fn zv_and_zvd_leave_no_residual_vibration_at_the_design_frequency() {
    for (f, zeta) in [(2.55, 0.04), (4.5, 0.05), (1.0, 0.0)] {
        let unshaped = residual_after(&Shaper::new(vec![1.0], vec![0.0]).unwrap(), f, zeta, 0.0);
        for sh in [Shaper::zv(f, zeta).unwrap(), Shaper::zvd(f, zeta).unwrap()] {
            assert!(sh.residual(f, zeta) < 1e-12, "{sh:?}");
            let r = residual_after(&sh, f, zeta, sh.delay());
            assert!(r < 1e-9 * unshaped.max(1.0), "{sh:?}: {r}");
            // Off the design frequency the residual is not zero: the tests can fail.
            assert!(sh.residual(1.2 * f, zeta) > 1e-3);
        }
        // ZVD is flat at the design frequency, ZV is not.
        let zv = Shaper::zv(f, zeta).unwrap();
        let zvd = Shaper::zvd(f, zeta).unwrap();
        assert!(zvd.residual(1.02 * f, zeta) < 0.1 * zv.residual(1.02 * f, zeta));
    }
}

#[test]
fn ei_meets_its_tolerance_at_the_design_frequency() {
    let sh = Shaper::ei(2.55, 0.04, 0.05).unwrap();
    assert!((sh.residual(2.55, 0.04) - 0.05).abs() < 1e-12);
    let (vmax, _) = sh.max_residual(0.8 * 2.55, 1.2 * 2.55, 0.04, 2001);
    assert!(vmax < 0.08, "EI over +-20%: {vmax}");
    assert!(Shaper::ei(2.55, 0.04, 0.7).is_err());
    assert!(Shaper::zv(-1.0, 0.04).is_err());
}

#[test]
fn si_shaper_meets_the_band_densely_and_is_no_longer_than_the_thesis_design() {
    let s = SiSettings::default();
    let d = design_si(&s).unwrap();
    assert!(d.status.is_success(), "{:?}", d.status);
    let (vmax, fmax) = d.shaper.max_residual(3.6, 5.4, 0.05, 20001);
    assert!(vmax <= 0.15 + 1e-6, "dense max {vmax} at {fmax} Hz");
    assert!(d.shaper.delay() <= 0.1766, "t3 = {}", d.shaper.delay());
    assert!((d.shaper.amplitudes.iter().sum::<f64>() - 1.0).abs() < 1e-8);
    let thesis = Shaper::new(vec![0.3369, 0.4069, 0.2542], vec![0.0, 0.0891, 0.1766]).unwrap();
    let (vt, _) = thesis.max_residual(3.6, 5.4, 0.05, 20001);
    println!(
        "ours {:?} at {:?}: {vmax:.5}; thesis: {vt:.5}",
        d.shaper.amplitudes, d.shaper.times
    );
    // The printed design is an SI shaper of the same kind: within a few percent of the bound.
    assert!(vt < 0.2, "thesis design residual {vt}");
}

#[test]
fn ztd_time_scales_recover_the_thesis_motion_length() {
    let zvd = Shaper::zvd(2.55, 0.04).unwrap();
    let t = recover_motion_length(0.4653, 0.6516, zvd.delay());
    let (a, ap) = ztd_scales(t, zvd.delay());
    assert!((a - 0.4653).abs() < 5e-4, "alpha {a}");
    assert!((ap - 0.6516).abs() < 5e-4, "alpha' {ap}");
    assert!((t - 0.734).abs() < 2e-3, "T = {t}");
}

#[test]
fn compensator_impulse_response_is_the_time_scaled_impulse_response() {
    // F * h = h(t/α')/α' (4.12): filter the sampled impulse response by F.
    let (f, zeta, ap) = (2.55, 0.04, 0.6516);
    let dt = 1e-4;
    let h: Vec<f64> = (0..20000)
        .map(|k| impulse_response(k as f64 * dt, f, zeta))
        .collect();
    let fh = compensate(&h, dt, ap, f, zeta);
    let scale = h.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let mut err = 0.0f64;
    for (k, v) in fh.iter().enumerate() {
        let t = k as f64 * dt;
        err = err.max((v - impulse_response(t / ap, f, zeta) / ap).abs());
    }
    assert!(err < 1e-4 * scale, "max error {err} of {scale}");
}

/// Simulated residual (max |y - 1| after the command's end) of the oscillator driven by `u`.
fn oscillator_residual(u: &robotics::shaping::ShapedPath, f: f64, zeta: f64) -> f64 {
    let w0 = 2.0 * PI * f;
    let rhs = |t: f64, x: &[f64], dx: &mut [f64]| {
        dx[0] = x[1];
        dx[1] = w0 * w0 * (u.at(t) - x[0]) - 2.0 * zeta * w0 * x[1];
    };
    let mut x: Vec<f64> = vec![0.0, 0.0];
    let mut worst = 0.0f64;
    let dt = 2e-3;
    for k in 0..1500 {
        let t = k as f64 * dt;
        if t >= u.motion_time {
            worst = worst.max((x[0] - 1.0).abs());
        }
        x = ocp_core::ode::rk45(rhs, t, t + dt, &x, 1e-10, 1e-12)
            .unwrap()
            .0;
    }
    worst
}

#[test]
fn path_shaping_modes_suppress_the_oscillator_and_keep_their_motion_times() {
    let (f, zeta, t_m) = (2.55, 0.04, 0.734);
    let s = |t: f64| 0.5 * (1.0 - (PI * t / t_m).cos());
    let zvd = Shaper::zvd(f, zeta).unwrap();
    let raw = shape_path(
        s,
        t_m,
        &Shaper::new(vec![1.0], vec![0.0]).unwrap(),
        ShapingMode::Conventional,
        f,
        zeta,
        1e-4,
        3.0,
    )
    .unwrap();
    let r0 = oscillator_residual(&raw, f, zeta);
    for (mode, t_end) in [
        (ShapingMode::Conventional, t_m + zvd.delay()),
        (ShapingMode::ZeroTimeDelay, t_m),
        (ShapingMode::ModifiedZeroTimeDelay, t_m),
    ] {
        let p = shape_path(s, t_m, &zvd, mode, f, zeta, 1e-4, 3.0).unwrap();
        assert!((p.motion_time - t_end).abs() < 1e-12);
        let r = oscillator_residual(&p, f, zeta);
        println!("{mode:?}: residual {r:.2e} vs unshaped {r0:.2e}");
        assert!(r < 2e-3 * r0, "{mode:?}: {r} vs {r0}");
        // The command reaches its end value at the motion time and stays.
        assert!((p.at(t_end + 1e-3) - 1.0).abs() < 1e-3 && (p.at(2.9) - 1.0).abs() < 1e-3);
    }
}
