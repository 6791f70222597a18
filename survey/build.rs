//! Links the system OpenBLAS, which provides the BLAS and LAPACK routines that
//! clarabel's PSD cone calls (`dgemm_`, `dsyevr_`, `dpotrf_`, ...). Found with
//! pkg-config (`openblas.pc`, installed by Debian's libopenblas-dev); the build fails
//! with the package to install when it is missing. Nothing is downloaded or compiled.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    if std::env::var_os("DOCS_RS").is_some() {
        return;
    }
    if let Err(e) = pkg_config::Config::new().probe("openblas") {
        panic!(
            "footmark-survey needs the system OpenBLAS (BLAS and LAPACK for the SDP \
             relaxation), found with pkg-config as `openblas`: {e}\n\
             On Debian: apt-get install libopenblas-dev pkg-config \
             (scripts/install-deps.sh installs it)"
        );
    }
}
