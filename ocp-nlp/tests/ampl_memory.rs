//! The `.nl` reader's memory limit: the estimate made from the header bounds what reading
//! really holds, and a header declaring more than the limit allows is refused before
//! anything of that size is allocated.

use ocp_nlp::ampl::{estimate_read_bytes, read_nl, NlError, ReadOptions};

use ocp_test_support::alloc;

#[global_allocator]
static COUNTING: alloc::Counting = alloc::Counting;

/// A text `.nl` of the chain `min sum x_i^2 + sum x_i  s.t.  x_i x_{i+1} + x_i + x_{i+1} <= 1`
/// with `n` variables, written as Pyomo writes it (bounds, a k segment, linear parts).
fn chain(n: usize) -> String {
    let m = n - 1;
    let mut s = format!(
        "g3 1 1 0\t# chain\n {n} {m} 1 0 0\t# vars, constraints, objectives, ranges, eqns\n \
         {m} 1 0 0 0 0\t# nonlinear constrs, objs; ccons\n 0 0\t# network\n \
         {n} {n} {n}\t# nonlinear vars\n 0 0 0 1\t# linear network; functions; arith, flags\n \
         0 0 0 0 0\t# discrete\n {} {n}\t# nonzeros in Jacobian, gradients\n 0 0\t# names\n \
         0 0 0 0 0\t# common exprs\n",
        2 * m
    );
    for i in 0..m {
        s += &format!("C{i}\no2\nv{i}\nv{}\n", i + 1);
    }
    s += &format!("O0 0\no54\n{n}\n");
    for i in 0..n {
        s += &format!("o5\nv{i}\nn2\n");
    }
    s += "r\n";
    for _ in 0..m {
        s += "1 1\n";
    }
    s += "b\n";
    for _ in 0..n {
        s += "0 -10 10\n";
    }
    s += &format!("k{}\n", n - 1);
    for j in 0..n - 1 {
        s += &format!("{}\n", 2 * j + 1);
    }
    for i in 0..m {
        s += &format!("J{i} 2\n{i} 1\n{} 1\n", i + 1);
    }
    s += &format!("G0 {n}\n");
    for i in 0..n {
        s += &format!("{i} 1\n");
    }
    s
}

/// A text `.nl` dense in expression nodes: `min sum_i (i + 0.5) x_i^3 / (x_i + i)`, every
/// node distinct, with `n` variables and no constraints.
fn dense_objective(n: usize) -> String {
    let mut s = format!(
        "g3 1 1 0\n {n} 0 1 0 0\n 0 1 0 0 0 0\n 0 0\n 0 {n} 0\n 0 0 0 1\n 0 0 0 0 0\n \
         0 0\n 0 0\n 0 0 0 0 0\nO0 0\no54\n{n}\n"
    );
    for i in 0..n {
        s += &format!("o3\no2\nn{i}.5\no5\nv{i}\nn3\no0\nv{i}\nn{i}\n");
    }
    s += "b\n";
    s += &"3\n".repeat(n);
    s
}

/// A generator of `.nl` text of `n` variables.
type Shape = fn(usize) -> String;

#[test]
fn the_estimate_bounds_what_reading_holds() {
    let shapes: [(&str, Shape); 2] = [("chain", chain), ("dense", dense_objective)];
    for ((shape, make), n) in shapes
        .iter()
        .flat_map(|s| [200, 5_000, 50_000].map(|n| (s, n)))
    {
        let text = make(n);
        let data = text.as_bytes();
        let (model, peak) = alloc::peak_during(|| read_nl(data, &ReadOptions::default()));
        let model = model.unwrap_or_else(|e| panic!("{shape} {n}: {e}"));
        assert_eq!(model.x.len(), n);
        let estimate = estimate_read_bytes(&model.header, data.len());
        println!(
            "{shape} n = {n}: file {} B, peak {peak} B, estimate {estimate} B, ratio {:.2}",
            data.len(),
            peak as f64 / estimate as f64
        );
        assert!(
            (peak as u128) <= estimate,
            "{shape} n = {n}: reading held {peak} bytes, the estimate was {estimate}"
        );
    }
}

#[test]
fn a_header_declaring_millions_of_variables_is_refused_before_allocating() {
    // 4.5 million variables and a b segment of that many free bounds: a file of 9 MB whose
    // model would need about a gigabyte.
    let n = 4_500_000;
    let mut text = format!(
        "g3 1 1 0\n {n} 0 1 0 0\n 0 0 0 0 0 0\n 0 0\n 0 0 0\n 0 0 0 1\n 0 0 0 0 0\n 0 0\n \
         0 0\n 0 0 0 0 0\nO0 0\nn0\nb\n"
    );
    text += &"3\n".repeat(n);
    let opts = ReadOptions {
        max_memory: 64 << 20,
        ..ReadOptions::default()
    };
    let (read, peak) = alloc::peak_during(|| read_nl(text.as_bytes(), &opts));
    let e = read.expect_err("above the limit");
    assert!(
        matches!(e, NlError::TooLarge { n_vars, .. } if n_vars == n),
        "{e}"
    );
    let msg = e.to_string();
    assert!(msg.contains("4500000 variables"), "{msg}");
    assert!(
        msg.contains("max_memory="),
        "the message names the fix: {msg}"
    );
    assert!(peak < 1 << 20, "refused after allocating {peak} bytes");
    // The same file under a limit it fits is read.
    let model = read_nl(text.as_bytes(), &ReadOptions::default()).expect("fits the default");
    assert_eq!(model.x.len(), n);
}
