//! Links libipopt from `IPOPT_LIB_DIR` (the directory holding libipopt.so, e.g. the unpacked
//! casadi wheel's `casadi/`), with an rpath to it so the binary finds it and its MUMPS at run time.
fn main() {
    println!("cargo:rerun-if-env-changed=IPOPT_LIB_DIR");
    let dir = std::env::var("IPOPT_LIB_DIR").unwrap_or_else(|_| {
        panic!("IPOPT_LIB_DIR is not set: the directory with libipopt.so (scripts/compare-ipopt.sh sets it)")
    });
    let so = std::path::Path::new(&dir).join("libipopt.so");
    if !so.exists() {
        panic!("IPOPT_LIB_DIR={dir}: no libipopt.so there");
    }
    println!("cargo:rustc-link-search=native={dir}");
    println!("cargo:rustc-link-lib=dylib=ipopt");
    println!("cargo:rustc-link-arg=-Wl,-rpath,{dir}");
}
