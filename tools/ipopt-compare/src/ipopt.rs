//! The few functions of Ipopt's C interface (IpStdCInterface.h of Ipopt 3.14: `ipindex` = int,
//! `ipnumber` = double, `bool` from stdbool.h) that the comparison needs, declared from the
//! documented C API, and a driver that hands any [`NlpProblem`] to Ipopt through them.

use hipspine::nlp::NlpProblem;
use std::ffi::{c_char, c_int, c_void, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

type Index = c_int;
type Number = f64;
type UserData = *mut c_void;
type IpoptProblem = *mut c_void;

type EvalF = extern "C" fn(Index, *const Number, bool, *mut Number, UserData) -> bool;
type EvalGradF = extern "C" fn(Index, *const Number, bool, *mut Number, UserData) -> bool;
type EvalG = extern "C" fn(Index, *const Number, bool, Index, *mut Number, UserData) -> bool;
type EvalJacG = extern "C" fn(
    Index,
    *const Number,
    bool,
    Index,
    Index,
    *mut Index,
    *mut Index,
    *mut Number,
    UserData,
) -> bool;
type EvalH = extern "C" fn(
    Index,
    *const Number,
    bool,
    Number,
    Index,
    *const Number,
    bool,
    Index,
    *mut Index,
    *mut Index,
    *mut Number,
    UserData,
) -> bool;
type Intermediate = extern "C" fn(
    Index,
    Index,
    Number,
    Number,
    Number,
    Number,
    Number,
    Number,
    Number,
    Number,
    Index,
    UserData,
) -> bool;

extern "C" {
    fn CreateIpoptProblem(
        n: Index,
        x_l: *const Number,
        x_u: *const Number,
        m: Index,
        g_l: *const Number,
        g_u: *const Number,
        nele_jac: Index,
        nele_hess: Index,
        index_style: Index,
        eval_f: EvalF,
        eval_g: EvalG,
        eval_grad_f: EvalGradF,
        eval_jac_g: EvalJacG,
        eval_h: EvalH,
    ) -> IpoptProblem;
    fn FreeIpoptProblem(p: IpoptProblem);
    fn AddIpoptStrOption(p: IpoptProblem, keyword: *const c_char, val: *const c_char) -> bool;
    fn AddIpoptNumOption(p: IpoptProblem, keyword: *const c_char, val: Number) -> bool;
    fn AddIpoptIntOption(p: IpoptProblem, keyword: *const c_char, val: Index) -> bool;
    fn SetIntermediateCallback(p: IpoptProblem, cb: Intermediate) -> bool;
    fn IpoptSolve(
        p: IpoptProblem,
        x: *mut Number,
        g: *mut Number,
        obj_val: *mut Number,
        mult_g: *mut Number,
        mult_x_l: *mut Number,
        mult_x_u: *mut Number,
        user_data: UserData,
    ) -> c_int;
    fn GetIpoptVersion(major: *mut c_int, minor: *mut c_int, release: *mut c_int);
}

/// The linked library's version (major, minor, release).
pub fn version() -> (i32, i32, i32) {
    let (mut a, mut b, mut c) = (0, 0, 0);
    // SAFETY: writes three ints.
    unsafe { GetIpoptVersion(&mut a, &mut b, &mut c) };
    (a, b, c)
}

/// One option of Ipopt's options list.
#[derive(Clone, Debug)]
pub enum Opt {
    Num(String, f64),
    Int(String, i32),
    Str(String, String),
}

/// What [`solve`] returns.
#[derive(Clone, Debug)]
pub struct IpoptResult {
    /// Ipopt's ApplicationReturnStatus.
    pub status: i32,
    /// The last iteration number the intermediate callback saw (restoration included).
    pub iterations: usize,
    /// Of them, in the restoration phase (alg_mod = 1).
    pub restoration_iterations: usize,
    pub objective: f64,
    pub x: Vec<f64>,
}

/// ApplicationReturnStatus as in IpReturnCodes_inc.h.
pub fn status_name(s: i32) -> &'static str {
    match s {
        0 => "Solve_Succeeded",
        1 => "Solved_To_Acceptable_Level",
        2 => "Infeasible_Problem_Detected",
        3 => "Search_Direction_Too_Small",
        4 => "Diverging_Iterates",
        5 => "User_Requested_Stop",
        6 => "Feasible_Point_Found",
        -1 => "Maximum_Iterations_Exceeded",
        -2 => "Restoration_Failed",
        -3 => "Error_In_Step_Computation",
        -4 => "Maximum_CpuTime_Exceeded",
        -5 => "Maximum_WallTime_Exceeded",
        -10 => "Not_Enough_Degrees_Of_Freedom",
        -11 => "Invalid_Problem_Definition",
        -12 => "Invalid_Option",
        -13 => "Invalid_Number_Detected",
        _ => "error",
    }
}

/// Converged in Ipopt's sense (solved, or to the acceptable level).
pub fn converged(s: i32) -> bool {
    s == 0 || s == 1
}

struct Data<'a> {
    p: &'a dyn NlpProblem,
    n: usize,
    m: usize,
    jac: Vec<(usize, usize)>,
    hess: Vec<(usize, usize)>,
    iterations: usize,
    restoration: usize,
    failed: bool,
}

/// Ipopt's bound for "no bound" is ±1e19 (nlp_lower/upper_bound_inf); infinities become ±1e20.
fn finite(v: f64) -> f64 {
    v.clamp(-1e20, 1e20)
}

fn guard(d: UserData, f: impl FnOnce(&mut Data) -> bool) -> bool {
    // SAFETY: `d` is the `&mut Data` passed to IpoptSolve, alive for the whole solve; Ipopt
    // calls back on the calling thread, one callback at a time.
    let data = unsafe { &mut *(d as *mut Data) };
    match catch_unwind(AssertUnwindSafe(|| f(data))) {
        Ok(ok) => ok,
        Err(_) => {
            data.failed = true;
            false
        }
    }
}

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

extern "C" fn eval_f(n: Index, x: *const Number, _new: bool, obj: *mut Number, d: UserData) -> bool {
    guard(d, |d| {
        // SAFETY: Ipopt passes arrays of the sizes it was given.
        let x = unsafe { std::slice::from_raw_parts(x, n as usize) };
        let f = d.p.objective(x);
        unsafe { *obj = f };
        f.is_finite()
    })
}

extern "C" fn eval_grad_f(n: Index, x: *const Number, _new: bool, g: *mut Number, d: UserData) -> bool {
    guard(d, |d| {
        let x = unsafe { std::slice::from_raw_parts(x, n as usize) };
        let g = unsafe { std::slice::from_raw_parts_mut(g, n as usize) };
        d.p.gradient(x, g);
        all_finite(g)
    })
}

extern "C" fn eval_g(n: Index, x: *const Number, _new: bool, m: Index, g: *mut Number, d: UserData) -> bool {
    guard(d, |d| {
        if m == 0 {
            return true;
        }
        let x = unsafe { std::slice::from_raw_parts(x, n as usize) };
        let g = unsafe { std::slice::from_raw_parts_mut(g, m as usize) };
        d.p.constraints(x, g);
        all_finite(g)
    })
}

#[allow(clippy::too_many_arguments)]
extern "C" fn eval_jac_g(
    n: Index,
    x: *const Number,
    _new: bool,
    _m: Index,
    nele: Index,
    irow: *mut Index,
    jcol: *mut Index,
    values: *mut Number,
    d: UserData,
) -> bool {
    guard(d, |d| {
        if values.is_null() {
            let r = unsafe { std::slice::from_raw_parts_mut(irow, nele as usize) };
            let c = unsafe { std::slice::from_raw_parts_mut(jcol, nele as usize) };
            for (k, &(i, j)) in d.jac.iter().enumerate() {
                r[k] = i as Index;
                c[k] = j as Index;
            }
            return true;
        }
        let x = unsafe { std::slice::from_raw_parts(x, n as usize) };
        let v = unsafe { std::slice::from_raw_parts_mut(values, nele as usize) };
        d.p.jacobian_values(x, v);
        all_finite(v)
    })
}

#[allow(clippy::too_many_arguments)]
extern "C" fn eval_h(
    n: Index,
    x: *const Number,
    _new_x: bool,
    obj_factor: Number,
    m: Index,
    lambda: *const Number,
    _new_lambda: bool,
    nele: Index,
    irow: *mut Index,
    jcol: *mut Index,
    values: *mut Number,
    d: UserData,
) -> bool {
    guard(d, |d| {
        if values.is_null() {
            let r = unsafe { std::slice::from_raw_parts_mut(irow, nele as usize) };
            let c = unsafe { std::slice::from_raw_parts_mut(jcol, nele as usize) };
            for (k, &(i, j)) in d.hess.iter().enumerate() {
                r[k] = i as Index;
                c[k] = j as Index;
            }
            return true;
        }
        let x = unsafe { std::slice::from_raw_parts(x, n as usize) };
        let zero = [0.0];
        let lam: &[f64] = if m == 0 { &zero[..0] } else { unsafe { std::slice::from_raw_parts(lambda, m as usize) } };
        let v = unsafe { std::slice::from_raw_parts_mut(values, nele as usize) };
        d.p.hessian_values(x, obj_factor, lam, v);
        all_finite(v)
    })
}

#[allow(clippy::too_many_arguments)]
extern "C" fn intermediate(
    alg_mod: Index,
    iter: Index,
    _obj: Number,
    _inf_pr: Number,
    _inf_du: Number,
    _mu: Number,
    _d_norm: Number,
    _reg: Number,
    _alpha_du: Number,
    _alpha_pr: Number,
    _ls: Index,
    d: UserData,
) -> bool {
    guard(d, |d| {
        d.iterations = iter.max(0) as usize;
        if alg_mod == 1 && iter > 0 {
            d.restoration += 1;
        }
        true
    })
}

fn c(s: &str) -> CString {
    CString::new(s).unwrap_or_else(|_| CString::new("(contains NUL)").unwrap())
}

/// One cold Ipopt solve of `p` from its own initial point with `options`.
pub fn solve(p: &dyn NlpProblem, options: &[Opt]) -> Result<IpoptResult, String> {
    let n = p.n_variables();
    let m = p.n_constraints();
    let (mut xl, mut xu, mut gl, mut gu) = (vec![0.0; n], vec![0.0; n], vec![0.0; m], vec![0.0; m]);
    p.bounds(&mut xl, &mut xu, &mut gl, &mut gu);
    for v in xl.iter_mut().chain(xu.iter_mut()).chain(gl.iter_mut()).chain(gu.iter_mut()) {
        *v = finite(*v);
    }
    let jac = p.jacobian_structure();
    let hess = p.hessian_structure();
    if let Some(&(i, j)) = hess.iter().find(|(i, j)| i < j) {
        return Err(format!("Hessian entry ({i}, {j}) is above the diagonal"));
    }
    let mut data = Data { p, n, m, jac, hess, iterations: 0, restoration: 0, failed: false };
    let mut x = vec![0.0; n];
    p.initial_point(&mut x);
    let mut g = vec![0.0; m];
    let mut lam = vec![0.0; m];
    let mut zl = vec![0.0; n];
    let mut zu = vec![0.0; n];
    let mut obj = f64::NAN;
    // SAFETY: the arrays outlive the problem; Ipopt copies the bounds in CreateIpoptProblem.
    let status = unsafe {
        let prob = CreateIpoptProblem(
            n as Index,
            xl.as_ptr(),
            xu.as_ptr(),
            m as Index,
            gl.as_ptr(),
            gu.as_ptr(),
            data.jac.len() as Index,
            data.hess.len() as Index,
            0,
            eval_f,
            eval_g,
            eval_grad_f,
            eval_jac_g,
            eval_h,
        );
        if prob.is_null() {
            return Err("CreateIpoptProblem returned NULL".into());
        }
        for o in options {
            let ok = match o {
                Opt::Num(k, v) => AddIpoptNumOption(prob, c(k).as_ptr(), *v),
                Opt::Int(k, v) => AddIpoptIntOption(prob, c(k).as_ptr(), *v),
                Opt::Str(k, v) => AddIpoptStrOption(prob, c(k).as_ptr(), c(v).as_ptr()),
            };
            if !ok {
                FreeIpoptProblem(prob);
                return Err(format!("Ipopt refused the option {o:?}"));
            }
        }
        SetIntermediateCallback(prob, intermediate);
        let s = IpoptSolve(
            prob,
            x.as_mut_ptr(),
            g.as_mut_ptr(),
            &mut obj,
            lam.as_mut_ptr(),
            zl.as_mut_ptr(),
            zu.as_mut_ptr(),
            &mut data as *mut Data as UserData,
        );
        FreeIpoptProblem(prob);
        s
    };
    if data.failed {
        return Err("a callback panicked".into());
    }
    let _ = (data.n, data.m);
    Ok(IpoptResult {
        status,
        iterations: data.iterations,
        restoration_iterations: data.restoration,
        objective: obj,
        x,
    })
}
