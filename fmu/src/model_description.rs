//! modelDescription.xml for FMI 2.0 and 3.0 and the instantiation token, generated from
//! the variable table so that neither can drift from the code.
//!
//! Units are carried by declared types in both versions (`<SimpleType><Real unit=..>`
//! in FMI 2, `<Float64Type unit=..>` in FMI 3): the `fmi` crate's FMI 3 parser rejects a
//! `unit` attribute on `<Float64>` itself.

use std::fmt::Write;

use crate::logging::log_categories;
use crate::model::FmuModel;
use crate::types::FmiVersion;
use crate::variables::{Causality, UnitDef, Value, VarType, Variable};

/// The instantiation token (FMI 2 `guid`, FMI 3 `instantiationToken`) of model `M`: a
/// hash of its name and of every row of its table that an importer relies on (name,
/// value reference, causality, variability, type, unit), so an archive whose XML does
/// not match the binary is refused.
pub fn instantiation_token<M: FmuModel>() -> String {
    let mut canon = String::from(M::MODEL_NAME);
    for v in M::table().variables() {
        let _ = write!(
            canon,
            "|{}:{}:{}:{}:{}",
            v.name,
            v.vr,
            v.causality.as_str(),
            v.variability.as_str(),
            match v.ty {
                VarType::Real { unit } => unit,
                VarType::Integer => "Integer",
                VarType::Boolean => "Boolean",
            }
        );
    }
    let a = fnv1a(canon.as_bytes(), 0xcbf2_9ce4_8422_2325);
    let b = fnv1a(canon.as_bytes(), 0x6c62_272e_07bb_0142);
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        (a >> 32) as u32,
        (a >> 16) as u16,
        a as u16,
        (b >> 48) as u16,
        b & 0xffff_ffff_ffff
    )
}

/// Who made the archive, under which terms, with what and when: `author`, `version`
/// (the crate's, from Cargo), `copyright`, `license` (the crate's SPDX expression; the
/// texts are in documentation/licenses/), `generationTool`, `generationDateAndTime`
/// ([`generation_date_and_time`]).
pub fn metadata_attributes() -> String {
    let when = generation_date_and_time();
    format!(
        " author=\"{}\" version=\"{}\" copyright=\"{}\" license=\"{}\" generationTool=\"hydromuscle-fmu {}\" generationDateAndTime=\"{when}\"",
        xml_escape(&authors()),
        env!("CARGO_PKG_VERSION"),
        xml_escape(&format!("Copyright (C) {} {}", &when[..4], authors())),
        xml_escape(&format!(
            "{} (texts of this code and of the statically linked crates: documentation/licenses/license.txt)",
            env!("CARGO_PKG_LICENSE")
        )),
        env!("CARGO_PKG_VERSION"),
    )
}

fn authors() -> String {
    env!("CARGO_PKG_AUTHORS").replace(':', ", ")
}

/// The time the description is generated, UTC, ISO 8601 (`xs:dateTime`, e.g.
/// `2025-06-12T19:14:14Z`): `SOURCE_DATE_EPOCH` (s since 1970, the reproducible-builds
/// convention) if set, else now.
pub fn generation_date_and_time() -> String {
    let secs = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.trim().parse::<i64>().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_secs() as i64)
                .unwrap_or(0)
        });
    utc_date_time(secs)
}

/// Seconds since 1970-01-01T00:00:00Z as `YYYY-MM-DDThh:mm:ssZ` (proleptic Gregorian).
pub fn utc_date_time(secs: i64) -> String {
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // civil date from days since the epoch (H. Hinnant's algorithm)
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

fn fnv1a(bytes: &[u8], offset: u64) -> u64 {
    bytes.iter().fold(offset, |h, &c| {
        (h ^ c as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Escapes text for an XML attribute.
pub fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            _ => out.push(c),
        }
    }
    out
}

fn fmt_f64(v: f64) -> String {
    // Rust's `{:?}` is the shortest text that parses back to the same bits.
    let s = format!("{v:?}");
    if s.ends_with(".0") {
        s[..s.len() - 2].to_string()
    } else {
        s
    }
}

fn start_text(v: &Value, version: FmiVersion) -> String {
    match *v {
        Value::Real(x) => fmt_f64(x),
        Value::Integer(i) => i.to_string(),
        Value::Boolean(b) => match (version, b) {
            (_, true) => "true".into(),
            (_, false) => "false".into(),
        },
    }
}

fn unit_definitions(units: &[&UnitDef], version: FmiVersion) -> String {
    let mut s = String::from("  <UnitDefinitions>\n");
    for u in units {
        let _ = write!(s, "    <Unit name=\"{}\">", xml_escape(u.name));
        let names = ["kg", "m", "s", "A", "rad"];
        let mut base = String::new();
        for (n, e) in names.iter().zip(u.base) {
            if e != 0 {
                let _ = write!(base, " {n}=\"{e}\"");
            }
        }
        // The `fmi` crate 0.8 FMI 3 schema spells the ampere exponent `a` (the standard:
        // `A`) and rejects the correct attribute; BaseUnit is optional, so FMI 3 units
        // with a current dimension (the volt-based gains) carry none.
        let skip = version == FmiVersion::Fmi3 && u.base[3] != 0;
        if !base.is_empty() && !skip {
            let _ = write!(s, "<BaseUnit{base}/>");
        }
        for (name, factor) in u.display {
            let _ = write!(
                s,
                "<DisplayUnit name=\"{}\" factor=\"{}\"/>",
                xml_escape(name),
                fmt_f64(*factor)
            );
        }
        s.push_str("</Unit>\n");
    }
    s.push_str("  </UnitDefinitions>\n");
    s
}

fn display_attr(u: &UnitDef) -> String {
    u.display
        .first()
        .map(|(d, _)| format!(" displayUnit=\"{}\"", xml_escape(d)))
        .unwrap_or_default()
}

fn log_categories_xml<M: FmuModel>() -> String {
    let mut s = String::from("  <LogCategories>\n");
    for (name, descr) in log_categories(M::EVENTS) {
        let _ = writeln!(
            s,
            "    <Category name=\"{name}\" description=\"{}\"/>",
            xml_escape(&descr)
        );
    }
    s.push_str("  </LogCategories>\n");
    s
}

fn default_experiment<M: FmuModel>() -> String {
    let e = M::DEFAULT_EXPERIMENT;
    format!(
        "  <DefaultExperiment startTime=\"{}\" stopTime=\"{}\" stepSize=\"{}\"/>\n",
        fmt_f64(e.start),
        fmt_f64(e.stop),
        fmt_f64(e.step)
    )
}

fn common_attrs<A>(v: &Variable<A>) -> String {
    let mut s = format!(
        "name=\"{}\" valueReference=\"{}\" causality=\"{}\" variability=\"{}\"",
        xml_escape(&v.name),
        v.vr,
        v.causality.as_str(),
        v.variability.as_str()
    );
    if v.causality == Causality::Output {
        s.push_str(" initial=\"calculated\"");
    } else if v.causality == Causality::Parameter {
        s.push_str(" initial=\"exact\"");
    }
    let _ = write!(s, " description=\"{}\"", xml_escape(&v.description));
    s
}

fn range_attrs<A>(v: &Variable<A>) -> String {
    let mut s = String::new();
    let int = matches!(v.ty, VarType::Integer);
    for (attr, val) in [("min", v.min), ("max", v.max)] {
        if let Some(x) = val {
            if int {
                let _ = write!(s, " {attr}=\"{}\"", x as i64);
            } else {
                let _ = write!(s, " {attr}=\"{}\"", fmt_f64(x));
            }
        }
    }
    s
}

/// modelDescription.xml of model `M` for FMI 2.0 co-simulation.
pub fn fmi2_model_description<M: FmuModel>() -> String {
    let table = M::table();
    let units = table.used_units();
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{}\" description=\"{}\"{} variableNamingConvention=\"structured\" numberOfEventIndicators=\"0\">",
        M::MODEL_NAME,
        instantiation_token::<M>(),
        xml_escape(M::DESCRIPTION),
        metadata_attributes(),
    );
    let _ = writeln!(
        x,
        "  <CoSimulation modelIdentifier=\"{}\" canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"false\"/>",
        M::MODEL_NAME
    );
    x.push_str(&unit_definitions(&units, FmiVersion::Fmi2));
    x.push_str("  <TypeDefinitions>\n");
    for u in &units {
        let _ = writeln!(
            x,
            "    <SimpleType name=\"{}\"><Real quantity=\"{}\" unit=\"{}\"{}/></SimpleType>",
            u.type_name,
            u.quantity,
            xml_escape(u.name),
            display_attr(u)
        );
    }
    x.push_str("  </TypeDefinitions>\n");
    x.push_str(&log_categories_xml::<M>());
    x.push_str(&default_experiment::<M>());
    x.push_str("  <ModelVariables>\n");
    // FMI 2 needs no independent variable, and FMI Library (libcosim) rejects one
    // without a start value: `time` is only in the FMI 3 description.
    let vars: Vec<&Variable<M::Access>> = table
        .variables()
        .iter()
        .filter(|v| v.causality != Causality::Independent)
        .collect();
    for (i, v) in vars.iter().enumerate() {
        let _ = writeln!(x, "    <!-- index {} -->", i + 1);
        let _ = write!(x, "    <ScalarVariable {}>", common_attrs(v));
        let start = v
            .start
            .map(|s| format!(" start=\"{}\"", start_text(&s, FmiVersion::Fmi2)))
            .unwrap_or_default();
        match v.ty {
            VarType::Real { unit } => {
                let u = table
                    .unit(unit)
                    .expect("unit in the table's units (tested)");
                let _ = write!(
                    x,
                    "<Real declaredType=\"{}\"{}{}/>",
                    u.type_name,
                    start,
                    range_attrs(v)
                );
            }
            VarType::Integer => {
                let _ = write!(x, "<Integer{}{}/>", start, range_attrs(v));
            }
            VarType::Boolean => {
                let _ = write!(x, "<Boolean{start}/>");
            }
        }
        x.push_str("</ScalarVariable>\n");
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    let outputs: Vec<usize> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();
    for i in &outputs {
        let _ = writeln!(x, "      <Unknown index=\"{i}\"/>");
    }
    x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for i in &outputs {
        let _ = writeln!(x, "      <Unknown index=\"{i}\"/>");
    }
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

/// modelDescription.xml of model `M` for FMI 3.0 co-simulation.
pub fn fmi3_model_description<M: FmuModel>() -> String {
    let table = M::table();
    let units = table.used_units();
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{}\" instantiationToken=\"{}\" description=\"{}\"{} variableNamingConvention=\"structured\">",
        M::MODEL_NAME,
        instantiation_token::<M>(),
        xml_escape(M::DESCRIPTION),
        metadata_attributes(),
    );
    let _ = writeln!(
        x,
        "  <CoSimulation modelIdentifier=\"{}\" canHandleVariableCommunicationStepSize=\"true\" canBeInstantiatedOnlyOncePerProcess=\"false\" canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\" providesDirectionalDerivatives=\"false\" providesAdjointDerivatives=\"false\" hasEventMode=\"false\" providesIntermediateUpdate=\"false\" canReturnEarlyAfterIntermediateUpdate=\"false\"/>",
        M::MODEL_NAME
    );
    x.push_str(&unit_definitions(&units, FmiVersion::Fmi3));
    x.push_str("  <TypeDefinitions>\n");
    for u in &units {
        let _ = writeln!(
            x,
            "    <Float64Type name=\"{}\" quantity=\"{}\" unit=\"{}\"{}/>",
            u.type_name,
            u.quantity,
            xml_escape(u.name),
            display_attr(u)
        );
    }
    x.push_str("  </TypeDefinitions>\n");
    x.push_str(&log_categories_xml::<M>());
    x.push_str(&default_experiment::<M>());
    x.push_str("  <ModelVariables>\n");
    for v in table.variables() {
        let start = v
            .start
            .map(|s| format!(" start=\"{}\"", start_text(&s, FmiVersion::Fmi3)))
            .unwrap_or_default();
        match v.ty {
            VarType::Real { unit } => {
                let u = table
                    .unit(unit)
                    .expect("unit in the table's units (tested)");
                let _ = writeln!(
                    x,
                    "    <Float64 {} declaredType=\"{}\"{}{}/>",
                    common_attrs(v),
                    u.type_name,
                    start,
                    range_attrs(v)
                );
            }
            VarType::Integer => {
                let _ = writeln!(
                    x,
                    "    <Int32 {}{}{}/>",
                    common_attrs(v),
                    start,
                    range_attrs(v)
                );
            }
            VarType::Boolean => {
                let _ = writeln!(x, "    <Boolean {}{}/>", common_attrs(v), start);
            }
        }
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    for v in table
        .variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
    {
        let _ = writeln!(x, "    <Output valueReference=\"{}\"/>", v.vr);
    }
    for v in table
        .variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
    {
        let _ = writeln!(x, "    <InitialUnknown valueReference=\"{}\"/>", v.vr);
    }
    x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

#[cfg(test)]
mod tests {
    use super::utc_date_time;

    #[test]
    fn utc_date_time_is_iso_8601_in_utc() {
        assert_eq!(utc_date_time(0), "1970-01-01T00:00:00Z");
        assert_eq!(utc_date_time(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(utc_date_time(1_749_755_654), "2025-06-12T19:14:14Z");
        assert_eq!(utc_date_time(-1), "1969-12-31T23:59:59Z");
    }
}
