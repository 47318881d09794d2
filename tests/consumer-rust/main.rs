//! A Rust program that uses libmarschner through its C ABI alone: the declarations
//! below are written by hand from the public headers (no generated bindings, no
//! crates), and the struct is the 1.0 layout, which every later library accepts
//! because the caller passes its own size. It checks the library against the
//! shared vectors of tests/vectors (closed forms computed without the library).
//!
//! usage: consumer-rust bcsdf.csv validation.csv
//! Builds with rustc 1.63 (Debian bookworm) and later.

use std::ffi::CStr;
use std::os::raw::c_char;
use std::process::ExitCode;

/// marschner_params_t as of 1.0 (params.h): the struct only grows at its end.
#[repr(C)]
#[derive(Clone, Copy)]
struct Params {
    size: usize,
    eta: f64,
    sigma_a: [f64; 3],
    eccentricity: f64,
    alpha: [f64; 3],
    beta: [f64; 3],
    glint_scale: f64,
    glint_width: f64,
    glint_fade: f64,
    glint_limit: f64,
}

/// The opaque marschner_model_t.
#[repr(C)]
struct Model {
    _opaque: [u8; 0],
}

type MarschnerResult = i32;

// result.h's codes, numbered explicitly there and never renumbered.
const SUCCESS: MarschnerResult = 0;
const ERROR_NULL_ARGUMENT: MarschnerResult = 1;
const ERROR_STRUCT_SIZE: MarschnerResult = 2;
const RESULT_NAMES: [&str; 16] = [
    "MARSCHNER_SUCCESS",
    "MARSCHNER_ERROR_NULL_ARGUMENT",
    "MARSCHNER_ERROR_STRUCT_SIZE",
    "MARSCHNER_ERROR_OUT_OF_MEMORY",
    "MARSCHNER_ERROR_INVALID_ETA",
    "MARSCHNER_ERROR_INVALID_SIGMA_A",
    "MARSCHNER_ERROR_INVALID_ECCENTRICITY",
    "MARSCHNER_ERROR_INVALID_ALPHA",
    "MARSCHNER_ERROR_INVALID_BETA",
    "MARSCHNER_ERROR_INVALID_GLINT_SCALE",
    "MARSCHNER_ERROR_INVALID_GLINT_WIDTH",
    "MARSCHNER_ERROR_INVALID_GLINT_FADE",
    "MARSCHNER_ERROR_INVALID_GLINT_LIMIT",
    "MARSCHNER_ERROR_INVALID_ANGLE",
    "MARSCHNER_ERROR_INVALID_DIRECTION",
    "MARSCHNER_ERROR_INVALID_FRAME",
];
// params.h: enum marschner_lobe.
const LOBE_R: usize = 0;
const LOBE_TT: usize = 1;

#[link(name = "marschner")]
extern "C" {
    fn marschner_version_number() -> u32;
    fn marschner_version_string() -> *const c_char;
    fn marschner_result_name(result: MarschnerResult) -> *const c_char;
    fn marschner_result_message(result: MarschnerResult) -> *const c_char;
    fn marschner_params_init(params: *mut Params, size: usize) -> MarschnerResult;
    fn marschner_params_tie_lobes(params: *mut Params) -> MarschnerResult;
    fn marschner_params_validate(params: *const Params) -> MarschnerResult;
    fn marschner_model_create(params: *const Params, out: *mut *mut Model) -> MarschnerResult;
    fn marschner_model_destroy(model: *mut Model);
    fn marschner_model_get_params(model: *const Model, out: *mut Params) -> MarschnerResult;
    fn marschner_eval_angles(
        model: *const Model,
        theta_i: f64,
        phi_i: f64,
        theta_r: f64,
        phi_r: f64,
        rgb: *mut f64,
        lobes: *mut f64,
    ) -> MarschnerResult;
    fn marschner_eval_angles_batch(
        model: *const Model,
        n: usize,
        theta_i: *const f64,
        phi_i: *const f64,
        theta_r: *const f64,
        phi_r: *const f64,
        rgb: *mut f64,
        lobes: *mut f64,
    ) -> MarschnerResult;
    fn marschner_eval_dirs(
        model: *const Model,
        wi: *const f64,
        wr: *const f64,
        tangent: *const f64,
        v: *const f64,
        rgb: *mut f64,
        lobes: *mut f64,
    ) -> MarschnerResult;
}

const REL_TOL_ANGLES: f64 = 1e-12; // bcsdf.csv's stated tolerance
const REL_TOL_DIRS: f64 = 1e-9; // directions add the rounding of building the vectors

fn c_text(p: *const c_char) -> String {
    assert!(!p.is_null(), "the library returned a NULL string");
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

fn name(code: MarschnerResult) -> String {
    c_text(unsafe { marschner_result_name(code) })
}

/// Owns a model; destroys it when dropped.
struct OwnedModel(*mut Model);

impl OwnedModel {
    fn new(params: &Params) -> Result<OwnedModel, MarschnerResult> {
        let mut model: *mut Model = std::ptr::null_mut();
        match unsafe { marschner_model_create(params, &mut model) } {
            SUCCESS => Ok(OwnedModel(model)),
            code => Err(code),
        }
    }

    fn eval_angles(&self, a: [f64; 4]) -> Result<([f64; 3], [f64; 9]), MarschnerResult> {
        let (mut rgb, mut lobes) = ([0.0; 3], [0.0; 9]);
        let rc = unsafe {
            marschner_eval_angles(self.0, a[0], a[1], a[2], a[3], rgb.as_mut_ptr(),
                                  lobes.as_mut_ptr())
        };
        if rc == SUCCESS { Ok((rgb, lobes)) } else { Err(rc) }
    }
}

impl Drop for OwnedModel {
    fn drop(&mut self) {
        unsafe { marschner_model_destroy(self.0) }
    }
}

fn defaults() -> Params {
    let mut p = std::mem::MaybeUninit::<Params>::uninit();
    let rc = unsafe { marschner_params_init(p.as_mut_ptr(), std::mem::size_of::<Params>()) };
    assert_eq!(rc, SUCCESS, "marschner_params_init with the 1.0 size");
    unsafe { p.assume_init() }
}

struct Checker {
    passed: usize,
    failed: usize,
}

impl Checker {
    fn check(&mut self, ok: bool, what: &str) {
        if ok {
            self.passed += 1;
        } else {
            self.failed += 1;
            println!("FAIL: {}", what);
        }
    }

    fn close(&mut self, got: f64, want: f64, rel: f64, what: &str) {
        let ok = (got - want).abs() <= rel * want.abs();
        self.check(ok, &format!("{}: got {:e}, want {:e}", what, got, want));
    }
}

/// Data rows of a vectors file: comments and the column header dropped.
fn rows(path: &str) -> Vec<(usize, Vec<String>)> {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {}", path, e));
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .map(|(k, l)| (k + 1, l.split(',').map(str::to_owned).collect()))
        .collect()
}

fn number(cell: &str, at: &str) -> f64 {
    cell.parse::<f64>().unwrap_or_else(|_| panic!("{}: not a number: {}", at, cell))
}

/// The direction at (theta, phi) in the frame u = x, v = y, w = z.
fn direction(theta: f64, phi: f64) -> [f64; 3] {
    [theta.sin(), theta.cos() * phi.cos(), theta.cos() * phi.sin()]
}

fn check_bcsdf(c: &mut Checker, path: &str) {
    for (line, cells) in rows(path) {
        let at = format!("{}:{}", path, line);
        assert_eq!(cells.len(), 14, "{}: 14 columns expected", at);
        let x: Vec<f64> = cells[1..].iter().map(|s| number(s, &at)).collect();
        let lobe = match cells[0].as_str() {
            "R" => LOBE_R,
            "TT" => LOBE_TT,
            other => panic!("{}: unknown lobe {}", at, other),
        };
        let mut p = defaults();
        p.eta = x[0];
        p.alpha[LOBE_R] = x[1];
        p.beta[LOBE_R] = x[2];
        assert_eq!(unsafe { marschner_params_tie_lobes(&mut p) }, SUCCESS);
        p.sigma_a = [x[3], x[4], x[5]];
        let model = match OwnedModel::new(&p) {
            Ok(m) => m,
            Err(code) => {
                c.check(false, &format!("{}: marschner_model_create: {}", at, name(code)));
                continue;
            }
        };
        let angles = [x[6], x[7], x[8], x[9]];
        let want = [x[10], x[11], x[12]];
        let (rgb, lobes) = match model.eval_angles(angles) {
            Ok(out) => out,
            Err(code) => {
                c.check(false, &format!("{}: marschner_eval_angles: {}", at, name(code)));
                continue;
            }
        };
        for ch in 0..3 {
            c.close(lobes[3 * lobe + ch], want[ch], REL_TOL_ANGLES,
                    &format!("{}: {} lobe, channel {}", at, cells[0], ch));
            if lobe == LOBE_R {
                // An opaque fiber: S is the R lobe alone.
                c.close(rgb[ch], want[ch], REL_TOL_ANGLES, &format!("{}: S, channel {}", at, ch));
            }
        }

        // The batch call over two copies gives the single call's bits.
        let (ti, pi, tr, pr) = ([x[6]; 2], [x[7]; 2], [x[8]; 2], [x[9]; 2]);
        let (mut brgb, mut blobes) = ([0.0f64; 6], [0.0f64; 18]);
        let rc = unsafe {
            marschner_eval_angles_batch(model.0, 2, ti.as_ptr(), pi.as_ptr(), tr.as_ptr(),
                                        pr.as_ptr(), brgb.as_mut_ptr(), blobes.as_mut_ptr())
        };
        let same = rc == SUCCESS
            && brgb.chunks(3).all(|s| s.iter().zip(&rgb).all(|(a, b)| a.to_bits() == b.to_bits()))
            && blobes.chunks(9).all(|s| s.iter().zip(&lobes).all(|(a, b)| a.to_bits() == b.to_bits()));
        c.check(same, &format!("{}: batch of two differs from the single call", at));

        let (wi, wr) = (direction(x[6], x[7]), direction(x[8], x[9]));
        let (u, v) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        let (mut drgb, mut dlobes) = ([0.0f64; 3], [0.0f64; 9]);
        let rc = unsafe {
            marschner_eval_dirs(model.0, wi.as_ptr(), wr.as_ptr(), u.as_ptr(), v.as_ptr(),
                                drgb.as_mut_ptr(), dlobes.as_mut_ptr())
        };
        c.check(rc == SUCCESS, &format!("{}: marschner_eval_dirs: {}", at, name(rc)));
        for ch in 0..3 {
            c.close(dlobes[3 * lobe + ch], want[ch], REL_TOL_DIRS,
                    &format!("{}: from directions, {} lobe, channel {}", at, cells[0], ch));
        }
    }
}

fn set_field(p: &mut Params, angles: &mut [f64; 4], field: &str, value: f64) -> bool {
    let indexed = |base: &str| -> Option<usize> {
        let rest = field.strip_prefix(base)?.strip_prefix('[')?.strip_suffix(']')?;
        rest.parse::<usize>().ok().filter(|&k| k < 3)
    };
    match field {
        "theta_i" => angles[0] = value,
        "phi_i" => angles[1] = value,
        "theta_r" => angles[2] = value,
        "phi_r" => angles[3] = value,
        "size" => p.size = value as usize,
        "eta" => p.eta = value,
        "eccentricity" => p.eccentricity = value,
        "glint_scale" => p.glint_scale = value,
        "glint_width" => p.glint_width = value,
        "glint_fade" => p.glint_fade = value,
        "glint_limit" => p.glint_limit = value,
        _ => {
            if let Some(k) = indexed("sigma_a") {
                p.sigma_a[k] = value;
            } else if let Some(k) = indexed("alpha") {
                p.alpha[k] = value;
            } else if let Some(k) = indexed("beta") {
                p.beta[k] = value;
            } else {
                return false;
            }
        }
    }
    true
}

fn check_validation(c: &mut Checker, path: &str) {
    for (line, cells) in rows(path) {
        let at = format!("{}:{}", path, line);
        assert_eq!(cells.len(), 4, "{}: 4 columns expected", at);
        let value = number(&cells[1], &at);
        let want = number(&cells[3], &at) as MarschnerResult;
        c.check(RESULT_NAMES.get(want as usize) == Some(&cells[2].as_str()),
                &format!("{}: code {} is {} here", at, want, cells[2]));
        let mut p = defaults();
        let mut angles = [0.1, 0.0, -0.2, 1.0];
        assert!(set_field(&mut p, &mut angles, &cells[0], value), "{}: unknown field", at);
        let got = if cells[0].starts_with("theta") || cells[0].starts_with("phi") {
            let model = OwnedModel::new(&p).expect("the defaults make a model");
            match model.eval_angles(angles) {
                Ok((rgb, _)) => {
                    c.check(rgb.iter().all(|s| s.is_finite() && *s >= 0.0),
                            &format!("{}: success with a non-finite or negative S", at));
                    SUCCESS
                }
                Err(code) => code,
            }
        } else {
            let validated = unsafe { marschner_params_validate(&p) };
            let created = match OwnedModel::new(&p) {
                Ok(_) => SUCCESS,
                Err(code) => code,
            };
            c.check(created == validated,
                    &format!("{}: validate gives {}, create gives {}", at, validated, created));
            validated
        };
        c.check(got == want, &format!("{}: {} = {}: got {}, want {}", at, cells[0], cells[1],
                                      name(got), cells[2]));
    }
}

fn check_abi(c: &mut Checker) {
    c.check(std::mem::size_of::<Params>() == 128, "the 1.0 struct is 128 bytes on LP64");
    let version = unsafe { marschner_version_number() };
    let text = c_text(unsafe { marschner_version_string() });
    let parts: Vec<u32> = text.split('.').filter_map(|s| s.parse().ok()).collect();
    c.check(parts.len() == 3 && parts[0] * 10000 + parts[1] * 100 + parts[2] == version,
            &format!("version {} and string {} disagree", version, text));
    c.check(version / 10000 == 1, &format!("major version 1 expected, loaded {}", text));

    for (code, want) in RESULT_NAMES.iter().enumerate() {
        let code = code as MarschnerResult;
        c.check(name(code) == *want, &format!("code {} is {}, expected {}", code, name(code), want));
        c.check(!c_text(unsafe { marschner_result_message(code) }).is_empty(),
                &format!("code {} has an empty message", code));
    }
    c.check(name(-1) == "MARSCHNER_UNKNOWN_RESULT", "an unknown code has the unknown name");

    // A size below the 1.0 struct is refused and nothing is written.
    let mut p = defaults();
    let before = p.eta;
    let rc = unsafe { marschner_params_init(&mut p, std::mem::size_of::<Params>() - 8) };
    c.check(rc == ERROR_STRUCT_SIZE && p.eta == before, "a short size is refused untouched");

    let rc = unsafe { marschner_model_create(std::ptr::null(), &mut std::ptr::null_mut()) };
    c.check(rc == ERROR_NULL_ARGUMENT, "a NULL params pointer is refused");

    // The model keeps and returns the 1.0 fields exactly.
    let mut p = defaults();
    p.eta = 1.6;
    p.sigma_a = [0.25, f64::INFINITY, 0.0];
    let model = OwnedModel::new(&p).expect("valid parameters");
    let mut back = defaults();
    back.eta = 0.0;
    let rc = unsafe { marschner_model_get_params(model.0, &mut back) };
    c.check(rc == SUCCESS && back.size == p.size && back.eta == 1.6
            && back.sigma_a[1] == f64::INFINITY && back.glint_limit == p.glint_limit,
            "marschner_model_get_params returns the fields it was given");
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 {
        eprintln!("usage: {} bcsdf.csv validation.csv", args[0]);
        return ExitCode::from(2);
    }
    let mut c = Checker { passed: 0, failed: 0 };
    check_abi(&mut c);
    check_bcsdf(&mut c, &args[1]);
    check_validation(&mut c, &args[2]);
    println!("rust consumer of libmarschner {}:", c_text(unsafe { marschner_version_string() }));
    println!("{} passed, {} failed", c.passed, c.failed);
    if c.failed == 0 { ExitCode::SUCCESS } else { ExitCode::FAILURE }
}
