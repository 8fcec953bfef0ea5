//! Expression construction: hash-consing, folding, printing, linear algebra.

use ocp_ad::linalg::{Mat3, Matrix, Vec3, Vector};
use ocp_ad::{Expr, Function, Scalar};

#[test]
fn hash_consing_makes_equal_structure_one_node() {
    let x = Expr::symbol("x");
    let y = Expr::symbol("y");
    let a = (x.sin() * &y + 2.0 * &x).exp();
    let b = (x.sin() * &y + 2.0 * &x).exp();
    assert_eq!(a, b);
    assert_eq!(a.id(), b.id());
    // Commutative operands are normalised.
    assert_eq!(&x + &y, &y + &x);
    assert_eq!(&x * &y, &y * &x);
    // Same name, distinct symbols.
    let x2 = Expr::symbol("x");
    assert_ne!(x, x2);
    assert_ne!(x.sin(), x2.sin());
}

#[test]
fn constant_folding_and_identities() {
    let x = Expr::symbol("x");
    assert_eq!((Expr::constant(2.0) * 3.0 + 1.0).as_constant(), Some(7.0));
    assert_eq!(Expr::constant(0.5).sin().as_constant(), Some(0.5f64.sin()));
    assert_eq!(&x + 0.0, x);
    assert_eq!(0.0 + &x, x);
    assert_eq!(&x * 1.0, x);
    assert_eq!((&x * 0.0).as_constant(), Some(0.0));
    assert_eq!((&x - &x).as_constant(), Some(0.0));
    assert_eq!((&x / &x).as_constant(), Some(1.0));
    assert_eq!(-(-&x), x);
    assert_eq!(x.powi(1), x);
    assert_eq!(x.powi(0).as_constant(), Some(1.0));
    assert_eq!(x.powf(2.0), x.powi(2));
    assert_eq!(x.powi(2).powi(3), x.powi(6));
    assert_eq!(&x - (-&x), &x + &x);
    assert_eq!(
        Expr::select(&Expr::constant(1.0), &x, &Expr::constant(3.0)),
        x
    );
    assert_eq!(x.min(&x), x);
    assert!(x.is_symbol());
    assert_eq!(x.name().as_deref(), Some("x"));
    assert_eq!(x.as_constant(), None);
}

#[test]
fn abs_and_sign_identities_hold_for_negative_values() {
    let x = Expr::symbol("x");
    assert_eq!(x.abs().abs(), x.abs());
    assert_eq!((-&x).abs(), x.abs());
    assert_eq!(x.sign().sign(), x.sign());
    // |sign(x)| is 1 for x < 0, not sign(x).
    let e = x.sign().abs();
    assert_ne!(e, x.sign());
    assert_eq!(e.eval_tree(std::slice::from_ref(&x), &[-2.0]), Some(1.0));
    let f = Function::new("abs_sign", &[&x], &[&e]).unwrap();
    assert_eq!(f.eval(&[-2.0]).unwrap(), vec![1.0]);
}

#[test]
fn display_is_infix_with_minimal_parentheses() {
    let x = Expr::symbol("x");
    let y = Expr::symbol("y");
    let two = Expr::constant(2.0);
    // Commutative operands are ordered by creation: x, y, then sin(x), then the product.
    assert_eq!((x.sin() * &y + &two).to_string(), "2 + y * sin(x)");
    assert_eq!((&x - (&y + 1.0)).to_string(), "x - (y + 1)");
    assert_eq!((&x - &y - &two).to_string(), "x - y - 2");
    assert_eq!(((&x + &y) * &x).to_string(), "x * (x + y)");
    assert_eq!((&x / (&y * &x)).to_string(), "x / (x * y)");
    assert_eq!((&x / &y / &two).to_string(), "x / y / 2");
    assert_eq!(x.powi(3).to_string(), "pow(x, 3)");
    assert_eq!((-(&x + &y)).to_string(), "-(x + y)");
    assert_eq!(x.atan2(&y).to_string(), "atan2(x, y)");
    assert_eq!(Expr::select(&x, &y, &two).to_string(), "select(x, y, 2)");
    assert_eq!(Expr::constant(0.1).to_string(), "0.1");
    assert_eq!((&x * -3.0).to_string(), "x * (-3)");
    assert_eq!((&x - Expr::constant(-3.0)).to_string(), "x - (-3)");
}

#[test]
fn long_chains_drop_without_stack_overflow() {
    let x = Expr::symbol("x");
    let mut e = x.clone();
    for _ in 0..200_000 {
        e = &e * 1.0001 + 0.5;
    }
    assert_eq!(Expr::dag_size(&[e.clone()]), 400_003);
    drop(e);
}

#[test]
fn eval_tree_matches_f64() {
    let x = Expr::symbol("x");
    let y = Expr::symbol("y");
    let f = (x.sin() * &y + 2.0 * &x).exp() / (1.0 + &y * &y);
    let v = f.eval_tree(&[x.clone(), y.clone()], &[0.3, 1.2]).unwrap();
    let r = ((0.3f64).sin() * 1.2 + 0.6).exp() / (1.0 + 1.44);
    assert!((v - r).abs() < 1e-14);
    assert_eq!(f.eval_tree(&[x], &[0.3]), None);
}

fn fk<T: Scalar>(q: &[T]) -> Vec3<T> {
    let r = Mat3::rot_z(&q[0]) * Mat3::rot_y(&q[1]) * Mat3::rot_x(&q[2]);
    r.mul_vec(&Vec3::from_f64([1.0, 0.0, 0.0])) + Vec3::from_f64([0.0, 0.0, 0.5])
}

#[test]
fn linalg_is_generic_and_rotations_are_orthogonal() {
    let q = [0.3, -0.7, 1.1];
    let r = Mat3::rot_z(q[0]) * Mat3::rot_y(q[1]) * Mat3::<f64>::rot_x(q[2]);
    let rtr = r.transpose() * r;
    for i in 0..3 {
        for j in 0..3 {
            let id = if i == j { 1.0 } else { 0.0 };
            assert!((rtr[(i, j)] - id).abs() < 1e-14);
        }
    }
    // rot_axis about z equals rot_z.
    let a = Mat3::<f64>::rot_axis(Vec3::new(0.0, 0.0, 2.0), 0.4);
    let b = Mat3::<f64>::rot_z(0.4);
    for i in 0..3 {
        for j in 0..3 {
            assert!((a[(i, j)] - b[(i, j)]).abs() < 1e-15);
        }
    }
    // skew(v) w = v x w
    let v = Vec3::new(1.0, 2.0, 3.0);
    let w = Vec3::new(-0.5, 0.25, 4.0);
    let d = Mat3::skew(&v) * w - v.cross(&w);
    assert!(d.norm() < 1e-15);
    // Same kinematics on Expr gives the same numbers.
    let qs = Expr::symbols("q", 3);
    let p = fk(&qs);
    let pf = fk(&q);
    for k in 0..3 {
        assert!((p[k].eval_tree(&qs, &q).unwrap() - pf[k]).abs() < 1e-14);
    }
    // Structural zeros of rotations stay zeros.
    assert_eq!(Mat3::<Expr>::rot_x(&qs[0]).m[0][1].as_constant(), Some(0.0));
}

#[test]
fn dynamic_matrices_check_shapes() {
    let a = Matrix::new(2, 3, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).unwrap();
    let b = a.transpose();
    let c = a.matmul(&b).unwrap();
    assert_eq!(c.as_slice(), &[14.0, 32.0, 32.0, 77.0]);
    assert!(a.matmul(&a).is_err());
    assert!(Matrix::new(2, 2, vec![1.0]).is_err());
    let v = Vector::new(vec![1.0, 1.0, 1.0]);
    assert_eq!(a.mul_vec(&v).unwrap().data, vec![6.0, 15.0]);
    assert!(v.dot(&Vector::zeros(2)).is_err());
    assert!(a.to_scalar().is_err());
    assert_eq!(a.get(5, 0), None);
}

#[test]
fn debug_of_a_huge_shared_dag_is_truncated() {
    let x = Expr::symbol("x");
    let mut e = x.clone();
    for _ in 0..200 {
        e = e.sin() * &e; // as a tree: 2^200 nodes
    }
    let s = format!("{e:?}");
    assert!(s.len() < 500 && s.ends_with(" ...)"), "{s}");
    assert_eq!(format!("{:?}", x.sin()), "Expr(sin(x))");
}
