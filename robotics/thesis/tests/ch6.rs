//! The shaper checks and the simulated comparison of the shaping methods (Chapters 3, 4, 6).

#[test]
fn shapers_report_has_the_issue_fields() {
    let r = thesis::ch6::run_shapers().unwrap();
    let j = serde_json::to_value(&r).unwrap();
    for k in ["si", "thesis_si"] {
        for f in ["amplitudes", "times", "max_residual_in_band"] {
            assert!(j[k][f].is_array() || j[k][f].is_number(), "{k}.{f}");
        }
    }
    for f in [
        "shaper",
        "delay_s",
        "motion_length_s",
        "alpha",
        "alpha_prime",
    ] {
        assert!(!j["ztd"][f].is_null(), "ztd.{f}");
    }
    assert_eq!(r.sensitivity.len(), 4);
    assert!(r.si.max_residual_in_band <= 0.15 + 1e-6);
    assert!(r.thesis_si.max_residual_in_band > r.si.max_residual_in_band);
}

#[test]
fn shaping_methods_compare_on_the_chapter_6_line() {
    let c = thesis::ch6::run_shaping_comparison(&[0.8, 1.0, 1.2]).unwrap();
    for m in &c.methods {
        println!("{m:?}");
    }
    for r in &c.robustness {
        println!("{r:?}");
    }
    let reference = &c.methods[0];
    assert!(reference.residual_tip_accel_mps2 > 1.0);
    for m in &c.methods[1..] {
        assert!(
            m.residual_tip_accel_mps2 < 0.02 * reference.residual_tip_accel_mps2,
            "{m:?}"
        );
    }
    // Conventional shaping pays with the delay; the zero-time-delay variants do not.
    assert!(c.methods[1].motion_time_s > c.tf + 0.3);
    assert!((c.methods[2].motion_time_s - c.tf).abs() < 1e-12);
    assert!((c.methods[3].motion_time_s - c.tf).abs() < 1e-12);
    // Both zero-time-delay variants accelerate the motion: higher peaks than the reference.
    // (Measured: the compensator's feedthrough 1/α'² makes the modified ZTD's commanded peak
    // acceleration higher than the ZTD's here, 17.0 vs 15.4 m/s², unlike the thesis's claim of a
    // smoother motion; only its shaped input before F(s) is less accelerated.)
    assert!(c.methods[2].peak_accel_mps2 > 1.2 * c.methods[0].peak_accel_mps2);
    assert!(c.methods[3].peak_accel_mps2 > 1.2 * c.methods[0].peak_accel_mps2);
    // Table 5.2: the reference and the slower conventional shaping stay within the limits;
    // the zero-time-delay variants, compared as they come, break them (measured: torque 1.28
    // and 1.36, torque rate 1.69 and 2.17 of the limits).
    assert!(c.methods[0].limits.within_limits && c.methods[1].limits.within_limits);
    assert!(!c.methods[2].limits.within_limits && !c.methods[3].limits.within_limits);
    assert!(c.methods[1].limits.max_ratio < c.methods[0].limits.max_ratio);
}
