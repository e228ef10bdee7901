//! An in-process FMI 2 master loop over this library's entry points (`Fmi2::<M>`, the
//! code behind the exported symbols), for any model: used to write the reference results
//! shipped in the archives and by the Rust tests and benchmark.

use std::ffi::CString;

use crate::fmi2::Fmi2;
use crate::instance::Instance;
use crate::model::FmuModel;
use crate::model_description::instantiation_token;
use crate::types::*;
use crate::variables::{Causality, VarType, Variable};

/// A time series: column names (first is `time`) and rows.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Column names.
    pub names: Vec<String>,
    /// Rows of values (booleans and integers as reals).
    pub rows: Vec<Vec<f64>>,
}

impl Series {
    /// CSV text with a header line (the format `fmpy.util.read_csv` reads).
    pub fn to_csv(&self) -> String {
        let mut s = self
            .names
            .iter()
            .map(|n| format!("\"{n}\""))
            .collect::<Vec<_>>()
            .join(",");
        s.push('\n');
        for r in &self.rows {
            let line: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
            s.push_str(&line.join(","));
            s.push('\n');
        }
        s
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// Runs model `M`'s default experiment (or `stop` seconds of it) with communication step
/// `step`, recording every output each `record_every` steps. Parameters keep their start
/// values except those in `params` (name, value) which are set before initialisation.
pub fn run<M: FmuModel>(
    stop: f64,
    step: f64,
    record_every: usize,
    params: &[(&str, f64)],
) -> Result<Series, String> {
    let name = CString::new("reference").unwrap();
    let token = CString::new(instantiation_token::<M>()).unwrap();
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    unsafe {
        let c = Fmi2::<M>::fmi2Instantiate(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            token.as_ptr(),
            std::ptr::null(),
            &callbacks,
            0,
            0,
        );
        if c.is_null() {
            return Err("fmi2Instantiate failed".into());
        }
        let result = experiment::<M>(c, stop, step, record_every, params);
        Fmi2::<M>::fmi2FreeInstance(c);
        result
    }
}

/// `Ok` for `fmi2OK`, otherwise the instance's last error after `what`.
///
/// # Safety
/// `c` is a live instance of `M`.
unsafe fn check<M: FmuModel>(c: fmi2Component, s: fmi2Status, what: &str) -> Result<(), String> {
    if s == FMI2_OK {
        Ok(())
    } else {
        let inst = unsafe { &*(c as *const Instance<M>) };
        Err(format!("{what}: {}", inst.last_error()))
    }
}

/// The experiment of [`run`] on the instance `c`: sets the parameters, initialises,
/// steps and records, terminates.
///
/// # Safety
/// `c` is a live, freshly instantiated instance of `M`.
unsafe fn experiment<M: FmuModel>(
    c: fmi2Component,
    stop: f64,
    step: f64,
    record_every: usize,
    params: &[(&str, f64)],
) -> Result<Series, String> {
    let table = M::table();
    let start = M::DEFAULT_EXPERIMENT.start;
    unsafe {
        for (n, v) in params {
            let var = table.by_name(n).ok_or(format!("no variable {n}"))?;
            let s = match var.ty {
                VarType::Real { .. } => Fmi2::<M>::fmi2SetReal(c, &var.vr, 1, v),
                VarType::Integer => Fmi2::<M>::fmi2SetInteger(c, &var.vr, 1, &(*v as i32)),
                VarType::Boolean => Fmi2::<M>::fmi2SetBoolean(c, &var.vr, 1, &((*v != 0.0) as i32)),
            };
            check::<M>(c, s, n)?;
        }
        let setup = Fmi2::<M>::fmi2SetupExperiment(c, 0, 0.0, start, 1, stop);
        check::<M>(c, setup, "setup")?;
        check::<M>(c, Fmi2::<M>::fmi2EnterInitializationMode(c), "enter init")?;
        check::<M>(c, Fmi2::<M>::fmi2ExitInitializationMode(c), "exit init")?;
        let outs: Vec<_> = table
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .collect();
        let mut names = vec!["time".to_string()];
        names.extend(outs.iter().map(|v| v.name.clone()));
        let record = |t: f64| -> Result<Vec<f64>, String> {
            let mut row = vec![t];
            for v in &outs {
                row.push(output::<M>(c, v)?);
            }
            Ok(row)
        };
        let n = ((stop - start) / step).round() as usize;
        let mut rows = vec![record(start)?];
        // Communication points t_k = t_0 + k step and steps h_k = t_(k+1) - t_k, as
        // fmpy computes them (h_k differs from `step` in the last bits): the model's
        // iterative solves make results depend on those bits.
        for k in 0..n {
            let t = start + k as f64 * step;
            let t_next = start + (k + 1) as f64 * step;
            check::<M>(c, Fmi2::<M>::fmi2DoStep(c, t, t_next - t, 1), "doStep")?;
            if (k + 1) % record_every == 0 {
                rows.push(record(t_next)?);
            }
        }
        check::<M>(c, Fmi2::<M>::fmi2Terminate(c), "terminate")?;
        Ok(Series { names, rows })
    }
}

/// The value of output `v` (an integer or boolean as a real).
///
/// # Safety
/// `c` is a live instance of `M`.
unsafe fn output<M: FmuModel>(c: fmi2Component, v: &Variable<M::Access>) -> Result<f64, String> {
    unsafe {
        match v.ty {
            VarType::Real { .. } => {
                let mut x = 0.0;
                check::<M>(c, Fmi2::<M>::fmi2GetReal(c, &v.vr, 1, &mut x), &v.name)?;
                Ok(x)
            }
            VarType::Integer => {
                let mut x = 0;
                check::<M>(c, Fmi2::<M>::fmi2GetInteger(c, &v.vr, 1, &mut x), &v.name)?;
                Ok(x as f64)
            }
            VarType::Boolean => {
                let mut x = 0;
                check::<M>(c, Fmi2::<M>::fmi2GetBoolean(c, &v.vr, 1, &mut x), &v.name)?;
                Ok(x as f64)
            }
        }
    }
}
