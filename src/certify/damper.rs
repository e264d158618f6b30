//! The hydraulic damper bench (10.1.1) as a certification procedure: the scenario of
//! [`super::damper_rig`] (P(V) and P(S) at the control rates after the bleed, the oil
//! cooled to at most 80 °C; hot at V2 until the oil reaches 80 °C, or reported as not
//! reaching it; cold from the climatic version's lowest temperature; the changes of
//! both forces and of the working diagram's area; the real rates against the ±5 % of
//! the method), reported like the others.

use super::damper_rig::{at_temperature, heated, oil_temperature, Bench, RateResult, HOT};

use super::{CrossCheck, Device, Plot, Progress, Report, Rig, Series, Table};

pub fn run(device: &mut Device, bench: &Bench, progress: &dyn Progress) -> Result<Report, String> {
    let (_, mount) = device.drive_interface()?;
    device.require_kind(crate::fmi::meta::DeviceKind::Damper, "the damper bench of 10.1.1")?;
    let mut r = Report::new("damper", "Hydraulic damper bench test (monograph 10.1.1)", &device.model, &device.path.display().to_string());
    r.setting("mount", device.mount_description(mount));
    r.setting("amplitude", format!("{} mm", bench.amplitude * 1e3));
    r.setting("bleed", format!("{} s", bench.bleed));
    r.setting("communication step", format!("{} s", bench.step));
    for (n, v) in &device.sets {
        r.setting(&format!("parameter {n}"), v);
    }
    r.setting("control rates", format!("{:?} m/s", bench.rates));
    r.setting("cold test", format!("{:.2} degC", bench.cold - 273.15));
    r.setting(
        "cooling",
        bench.cool_above.map_or("none".into(), |c| {
            format!("the drive stops at the end of a cycle with the oil above {:.0} degC until it has cooled 10 K", c - 273.15)
        }),
    );
    for (name, v) in
        [("--amplitude", bench.amplitude), ("--step", bench.step)].into_iter().chain(bench.rates.iter().map(|&v| ("a control rate", v)))
    {
        if !(v > 0.0 && v.is_finite()) {
            return Err(format!("{name} = {v}: must be a finite number > 0"));
        }
    }
    if !(bench.bleed >= 0.0 && bench.bleed.is_finite() && bench.cold > 0.0 && bench.cold.is_finite()) {
        return Err(format!(
            "--bleed = {} s, cold test at {} K: the bleed must be >= 0 and the temperature > 0 K",
            bench.bleed, bench.cold
        ));
    }
    let t_oil = oil_temperature(device);
    let mut results: Vec<RateResult> = vec![];
    for (i, &v) in bench.rates.iter().enumerate() {
        progress.update(i as u64, 6, "control rates");
        results.push(bench.run_rate(device, v)?);
    }
    let mut labels: Vec<String> = results.iter().map(|x| format!("V = {} m/s", x.rate)).collect();
    if let (Some(_), Some(_)) = (device.var("T_start"), t_oil) {
        progress.update(4, 6, "hot run");
        results.push(heated(bench, device, HOT)?);
        progress.update(5, 6, "cold run");
        results.push(at_temperature(bench, device, bench.cold)?);
        labels.push("V2 hot (80 degC)".into());
        labels.push(format!("V2 cold ({:.0} degC)", bench.cold - 273.15));
        let (base, hot, cold) = (&results[1], &results[4], &results[5]);
        let changes = [
            ("ext", "extension force", base.p_extension, hot.p_extension, cold.p_extension),
            ("comp", "compression force", base.p_compression, hot.p_compression, cold.p_compression),
            ("area", "working diagram area", base.area, hot.area, cold.area),
        ];
        let reached = hot.t_oil.is_some_and(|t| t >= HOT - 0.5);
        for (key, what, b, h, c) in changes {
            // The extension force keeps the keys the bench had before ("hot_change").
            let suffix = if key == "ext" { String::new() } else { format!("_{key}") };
            let label = format!("{what} change at V2, 80 degC");
            if reached {
                r.figure(&format!("hot_change{suffix}"), &label, h / b - 1.0, "", "%", 100.0);
            } else {
                let why = format!(
                    "the oil reached only {:.1} degC after {:.0} s of bleeding at V2 (the bench's cap); the hot test's 80 degC is not reached",
                    hot.t_oil.unwrap_or(f64::NAN) - 273.15,
                    super::damper_rig::HOT_BLEED_CAP
                );
                r.undetermined(&format!("hot_change{suffix}"), &label, "", "%", 100.0, &why);
            }
            let label = format!("{what} change at V2, {:.0} degC", bench.cold - 273.15);
            r.figure(&format!("cold_change{suffix}"), &label, c / b - 1.0, "", "%", 100.0);
        }
        if !reached {
            labels[4] = format!("V2 hot (80 degC not reached: {:.1} degC)", hot.t_oil.unwrap_or(f64::NAN) - 273.15);
        }
    } else {
        r.notes.push("The FMU has no oil temperature (T_oil, T_start): no hot and cold runs.".into());
    }
    for (x, key) in results.iter().zip(["V1", "V2", "V3", "V4"]) {
        r.figure(
            &format!("rate_dev_{key}"),
            &format!("real rate against the control rate {} m/s", x.rate),
            x.real_rate / x.rate - 1.0,
            "",
            "%",
            100.0,
        );
        if let Some(t) = x.t_max {
            r.temperature(&format!("T_max_{key}"), &format!("highest oil temperature at {} m/s", x.rate), t);
        }
        if x.pauses > 0 {
            r.notes.push(format!("V = {} m/s: the drive stopped {} time(s) to cool the oil ({:.0} s in all).", x.rate, x.pauses, x.paused));
        }
    }
    let mut table = Table::new("control forces", &["rate [m/s]", "P extension [N]", "P compression [N]", "P(S) area [J]", "T_oil [K]"]);
    for x in &results {
        table.rows.push(vec![x.rate, x.p_extension, x.p_compression, x.area, x.t_oil.unwrap_or(f64::NAN)]);
    }
    for (x, key) in results.iter().zip(["V1", "V2", "V3", "V4"]) {
        r.figure(&format!("P_ext_{key}"), &format!("extension force at {} m/s", x.rate), x.p_extension, "N", "kN", 1e-3);
        r.figure(&format!("P_comp_{key}"), &format!("compression force at {} m/s", x.rate), x.p_compression, "N", "kN", 1e-3);
        r.figure(&format!("area_{key}"), &format!("working diagram area at {} m/s", x.rate), x.area, "J", "J", 1.0);
    }
    r.tables.push(table);
    let mut pv = Plot {
        file: "pv.png".into(),
        title: "Power characteristic P(V)".into(),
        x_label: "rate V, m/s".into(),
        y_label: "force P, kN (extension > 0)".into(),
        series: vec![],
    };
    let mut ps = Plot {
        file: "ps.png".into(),
        title: "Working diagrams P(S)".into(),
        x_label: "stroke S, mm".into(),
        y_label: "force P, kN".into(),
        series: vec![],
    };
    let mut cycles = Table::new("working_diagrams", &["run", "t [s]", "S [m]", "v [m/s]", "P [N]"]);
    let mut first = Table::new("power_characteristic", &["run", "|v| [m/s]", "P extension [N]", "P compression [N]"]);
    for (i, (x, label)) in results.iter().zip(&labels).enumerate() {
        pv.series.push(Series {
            label: format!("{label}, extension"),
            points: x.pv.iter().map(|p| (p.0, p.1 * 1e-3)).collect(),
            dots: false,
        });
        pv.series.push(Series {
            label: format!("{label}, compression"),
            points: x.pv.iter().map(|p| (p.0, p.2 * 1e-3)).collect(),
            dots: false,
        });
        ps.series.push(Series { label: label.clone(), points: x.cycle.iter().map(|c| (c.1 * 1e3, c.3 * 1e-3)).collect(), dots: false });
        cycles.rows.extend(x.cycle.iter().map(|c| vec![i as f64, c.0, c.1, c.2, c.3]));
        first.rows.extend(x.pv.iter().map(|p| vec![i as f64, p.0, p.1, p.2]));
    }
    pv.series.push(Series {
        label: "second method".into(),
        points: results[..4].iter().flat_map(|x| [(x.rate, x.p_extension * 1e-3), (x.rate, x.p_compression * 1e-3)]).collect(),
        dots: true,
    });
    r.plots.push(pv);
    r.plots.push(ps);
    r.traces.push(first);
    r.traces.push(cycles);
    r.notes.push(format!("Runs: {}.", labels.iter().enumerate().map(|(i, l)| format!("{i} {l}")).collect::<Vec<_>>().join(", ")));
    // Cross-check: two seconds of the V2 drive from rest.
    let mut rig = Rig::new(device, "crosscheck")?;
    rig.record();
    let (a, h) = (bench.amplitude, bench.step);
    let w = bench.rates[1] / a;
    let n = (2.0 / h).round() as usize;
    for k in 0..n {
        let t = k as f64 * h;
        rig.step(a * (w * t).sin(), a * w * (w * t).cos(), h)?;
    }
    if let Some((inputs, reference)) = rig.recorded() {
        r.crosscheck = Some(CrossCheck { model: device.model.clone(), inputs, reference, step: h, stop: n as f64 * h });
    }
    progress.update(6, 6, "done");
    // The monograph's criteria (a standard's replace them: `Report::judge`).
    let criteria = super::monograph_criteria(&r.procedure);
    r.judge(&criteria);
    Ok(r)
}
