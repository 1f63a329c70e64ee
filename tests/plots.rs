//! The plot views render to SVG with their expected elements, reject non-finite input with the
//! series and index, survive empty/constant data and tiny canvases, and map clicks back to data.
//! Example SVGs are written to `target/plot-examples/` for review.

use hipspine::plot::*;
use plotters::prelude::*;

fn example_dir() -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/plot-examples");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn save(name: &str, svg: &str) {
    std::fs::write(example_dir().join(name), svg).unwrap();
}

/// Width and height of an SVG from its root element.
fn svg_size(svg: &str) -> (u32, u32) {
    let attr = |name: &str| -> u32 {
        let key = format!("{name}=\"");
        let start = svg.find(&key).unwrap() + key.len();
        svg[start..].split('"').next().unwrap().parse().unwrap()
    };
    (attr("width"), attr("height"))
}

fn checked(svg: String) -> String {
    let (w, h) = svg_size(&svg);
    assert_on_canvas(&svg, w, h);
    svg
}

fn count(svg: &str, needle: &str) -> usize {
    svg.matches(needle).count()
}

/// Exponential stiffening law M = a (exp(b θ) − 1) sampled to `max_deg`, rotation scaled down by
/// `stiffness` (illustrative data only; the spine module supplies the real curves).
fn synthetic_curve(label: &str, stiffness: f64, line: LineKind, colour: usize) -> MomentRotationCurve {
    let theta: Vec<f64> = (0..=40).map(|k| k as f64 * 0.3).collect();
    let moment = |t: f64, a: f64, b: f64| a * ((b * t * stiffness).exp() - 1.0);
    MomentRotationCurve {
        label: label.into(),
        flexion_moment_nm: theta.iter().map(|&t| moment(t, 0.4, 0.33).min(12.0)).collect(),
        flexion_rotation_deg: theta.clone(),
        extension_moment_nm: theta.iter().map(|&t| moment(t, 0.6, 0.45).min(12.0)).collect(),
        extension_rotation_deg: theta,
        line,
        colour: Some(colour),
    }
}

fn moment_rotation_example() -> MomentRotationPlot {
    MomentRotationPlot {
        curves: vec![
            synthetic_curve("normal (stiffness 1.0)", 1.0, LineKind::Dashed, 5),
            synthetic_curve("current (stiffness 1.5)", 1.5, LineKind::Solid, 0),
        ],
        ..MomentRotationPlot::default()
    }
}

fn percent() -> Vec<f64> {
    (0..=50).map(|k| k as f64 * 2.0).collect()
}

fn time_series_example() -> TimeSeriesPlot {
    let p = percent();
    let tilt = |amp: f64| p.iter().map(|&x| 10.0 + amp * (std::f64::consts::PI * x / 100.0).sin() - 0.1 * x).collect();
    TimeSeriesPlot {
        title: "Pelvic tilt".into(),
        y_label: "pelvic tilt (deg)".into(),
        series: vec![
            TimeSeries {
                name: "normal spine (reference)".into(),
                percent_motion: p.clone(),
                values_deg: tilt(15.0),
                line: LineKind::Dashed,
                colour: Some(5),
            },
            TimeSeries {
                name: "current patient".into(),
                percent_motion: p.clone(),
                values_deg: tilt(25.0),
                line: LineKind::Solid,
                colour: Some(0),
            },
        ],
        band: None,
        cursor_percent: Some(40.0),
        highlight: Some(HighlightMarker { label: "critical instant".into(), percent_motion: 50.0, value_deg: 30.0 }),
        y_range_deg: None,
    }
}

fn aid_time_series_example() -> TimeSeriesPlot {
    let p = percent();
    let aid = |base: f64| p.iter().map(|&x| base - 22.0 * (-((x - 25.0) / 12.0).powi(2)).exp()).collect();
    TimeSeriesPlot {
        title: "Angular impingement distance".into(),
        y_label: "AID (deg)".into(),
        series: vec![
            TimeSeries {
                name: "recommended 42° inc, 29° ant".into(),
                percent_motion: p.clone(),
                values_deg: aid(26.0),
                line: LineKind::Solid,
                colour: Some(0),
            },
            TimeSeries {
                name: "manual 42° inc, 23° ant".into(),
                percent_motion: p.clone(),
                values_deg: aid(19.0),
                line: LineKind::Dashed,
                colour: Some(1),
            },
        ],
        band: Some(ShadedBand { label: "impingement (AID ≤ 0)".into(), y_min_deg: None, y_max_deg: Some(0.0) }),
        cursor_percent: Some(25.0),
        highlight: Some(HighlightMarker { label: "minimum AID".into(), percent_motion: 26.0, value_deg: -3.0 }),
        y_range_deg: Some((-10.0, 40.0)),
    }
}

/// A 41 × 41 grid, 20–60° inclination × 0–40° anteversion, with an impingement corner.
fn aid_map_example() -> AidMapPlot {
    let inclination_deg: Vec<f64> = (0..41).map(|i| 20.0 + i as f64).collect();
    let anteversion_deg: Vec<f64> = (0..41).map(|j| j as f64).collect();
    let mut min_aid_deg = Vec::new();
    for &ant in &anteversion_deg {
        for &inc in &inclination_deg {
            min_aid_deg.push(
                25.0 - 0.04 * (ant - 28.0_f64).powi(2) - 0.02 * (inc - 42.0_f64).powi(2) - 0.2 * (25.0 - ant).max(0.0),
            );
        }
    }
    AidMapPlot {
        inclination_deg,
        anteversion_deg,
        min_aid_deg,
        optimum: Some(CupOrientation { inclination_deg: 42.0, anteversion_deg: 28.8 }),
        manual: Some(CupOrientation { inclination_deg: 42.0, anteversion_deg: 23.0 }),
        ..AidMapPlot::default()
    }
}

fn stick_figure_example(critical: bool) -> StickFigurePlot {
    let p = |name: &str, x_m: f64, y_m: f64| BodyPoint { name: name.into(), x_m, y_m };
    let points = vec![
        p("toe", 0.18, 0.0),
        p("ankle", 0.0, 0.08),
        p("knee", 0.12, 0.5),
        p("hip", -0.25, 0.6),
        p("S1-L5", -0.33, 0.72),
        p("L3-L2", -0.28, 0.85),
        p("T6-T5", -0.15, 1.1),
        p("shoulder", -0.08, 1.22),
        p("head", -0.02, 1.42),
    ];
    let bone = |a: &str, b: &str, highlighted: bool| Bone { from: a.into(), to: b.into(), highlighted };
    StickFigurePlot {
        title: if critical { "t = 0.62 s (38 % motion)".into() } else { "t = 0.20 s (12 % motion)".into() },
        points,
        bones: vec![
            bone("toe", "ankle", false),
            bone("ankle", "knee", false),
            bone("knee", "hip", false),
            bone("hip", "S1-L5", true),
            bone("S1-L5", "L3-L2", false),
            bone("L3-L2", "T6-T5", false),
            bone("T6-T5", "shoulder", false),
            bone("shoulder", "head", false),
        ],
        ground_y_m: 0.0,
        chair: Some(ChairOutline { seat_height_m: 0.48, seat_front_x_m: -0.12, seat_back_x_m: -0.55 }),
        critical,
    }
}

/// Every coordinate in the SVG (x, y, cx, cy, x1…y2, points) lies on the canvas (±2 px), and no
/// text says NaN or inf: nothing non-finite or wildly out of range reached the backend.
fn assert_on_canvas(svg: &str, width: u32, height: u32) {
    assert!(!svg.contains("NaN") && !svg.contains("inf"), "non-finite text in SVG");
    let (w, h) = (width as f64 + 2.0, height as f64 + 2.0);
    let mut checked = 0;
    for piece in svg.split('<').skip(1) {
        let tag = piece.split('>').next().unwrap();
        for attr in tag.split_whitespace().skip(1) {
            let Some((name, value)) = attr.split_once('=') else { continue };
            let value = value.trim_matches(|c| c == '"' || c == '/');
            let numbers: Vec<f64> = value.split([',', ' ']).filter_map(|v| v.parse().ok()).collect();
            let limit = match name {
                "x" | "cx" | "x1" | "x2" => w,
                "y" | "cy" | "y1" | "y2" => h,
                _ => continue,
            };
            for v in numbers {
                assert!((-2.0..=limit).contains(&v), "{name}={v} off a {width}x{height} canvas in <{tag}>");
                checked += 1;
            }
        }
        if let Some(start) = tag.find(" points=\"") {
            let list = tag[start + 9..].split('"').next().unwrap();
            for pair in list.split_whitespace() {
                let (x, y) = pair.split_once(',').unwrap();
                let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
                assert!((-2.0..=w).contains(&x) && (-2.0..=h).contains(&y), "point {x},{y} off canvas");
                checked += 1;
            }
        }
    }
    assert!(checked > 0 || svg.len() < 400, "no coordinates found");
}

/// Draws on an SVG backend and returns the SVG text with the layout.
fn draw_svg<F>(width: u32, height: u32, draw: F) -> (String, Result<PlotLayout, PlotError>)
where
    F: FnOnce(&DrawingArea<SVGBackend<'_>, plotters::coord::Shift>) -> Result<PlotLayout, PlotError>,
{
    let mut svg = String::new();
    let layout = {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        let layout = draw(&root);
        root.present().unwrap();
        layout
    };
    assert_on_canvas(&svg, width, height);
    (svg, layout)
}

#[test]
fn moment_rotation_view_shows_curves_table7_ranges_and_model_markers() {
    let svg = checked(render_svg_moment_rotation(&moment_rotation_example(), 640, 440).unwrap());
    save("moment_rotation.svg", &svg);
    for text in [
        "normal (stiffness 1.0)",
        "current (stiffness 1.5)",
        "in vitro ROM range (Table 7)",
        "model (Table 7)",
        "moment (N·m)",
        "rotation (deg)",
    ] {
        assert!(svg.contains(text), "missing `{text}`");
    }
    // Two solid branches (each one polyline) and many dash segments; 4 error bars of 3 lines.
    assert!(count(&svg, "<polyline") > 30, "{} polylines", count(&svg, "<polyline"));
    // Four model markers: triangles (polygons) plus one in the legend, in vermillion.
    assert!(count(&svg, "<polygon") >= 5);
    assert!(svg.to_uppercase().contains("#D55E00"));
}

#[test]
fn time_series_view_shows_series_legend_cursor_and_critical_marker() {
    let svg = checked(render_svg_time_series(&time_series_example(), 640, 360).unwrap());
    save("time_series_pelvic_tilt.svg", &svg);
    for text in ["normal spine (reference)", "current patient", "critical instant", "pelvic tilt (deg)", "motion (%)"] {
        assert!(svg.contains(text), "missing `{text}`");
    }
    assert!(count(&svg, "<circle") >= 2, "critical marker and its legend");
    let aid = checked(render_svg_time_series(&aid_time_series_example(), 640, 360).unwrap());
    save("time_series_aid.svg", &aid);
    assert!(aid.contains("impingement (AID ≤ 0)"));
    // The shaded band is a filled vermillion rectangle.
    assert!(aid.to_uppercase().contains("FILL=\"#B2182B\""), "red band");
}

#[test]
fn aid_map_of_41_by_41_renders_with_lewinnek_box_and_markers() {
    // (no timing here: a test's wall time depends on the machine's load, not on the code)
    let plot = aid_map_example();
    let svg = checked(render_svg_aid_map(&plot, 640, 480).unwrap());
    save("aid_map.svg", &svg);
    assert!(count(&svg, "<rect") >= 41 * 41);
    for text in [
        "Lewinnek zone",
        "optimum 42.0° inc, 28.8° ant",
        "manual 42.0° inc, 23.0° ant",
        "min AID (deg)",
        "impingement",
        "cup inclination (deg)",
        "cup anteversion (deg)",
    ] {
        assert!(svg.contains(text), "missing `{text}`");
    }
}

/// Finds `<rect x=".." y=".." width=".." height=".." ... stroke="#000000"` with no fill (the outline).
fn outline_rects(svg: &str) -> Vec<(f64, f64, f64, f64)> {
    let attr = |tag: &str, name: &str| -> Option<f64> {
        let key = format!(" {name}=\"");
        let start = tag.find(&key)? + key.len();
        tag[start..].split('"').next()?.parse().ok()
    };
    svg.split("<rect")
        .skip(1)
        .map(|t| t.split("/>").next().unwrap())
        .filter(|t| t.contains("fill=\"none\"") && t.contains("stroke=\"#000000\""))
        .filter_map(|t| Some((attr(t, "x")?, attr(t, "y")?, attr(t, "width")?, attr(t, "height")?)))
        .collect()
}

#[test]
fn lewinnek_box_in_the_svg_maps_back_to_its_angles() {
    let (svg, layout) = draw_svg(640, 480, |a| draw_aid_map(a, &aid_map_example()));
    let layout = layout.unwrap();
    // The zone outline is the largest unfilled black rectangle (the legend swatch is 20 px wide).
    let (x, y, w, h) = outline_rects(&svg).into_iter().max_by(|a, b| a.2.total_cmp(&b.2)).expect("zone outline");
    let (inc_lo, ant_hi) = layout.pixel_to_data(x, y).unwrap();
    let (inc_hi, ant_lo) = layout.pixel_to_data(x + w, y + h).unwrap();
    let deg_per_px = (layout.x_range.1 - layout.x_range.0) / (layout.right_px - layout.left_px) as f64;
    let tol = 1.5 * deg_per_px;
    for (got, want) in [(inc_lo, 30.0), (inc_hi, 50.0), (ant_lo, 5.0), (ant_hi, 25.0)] {
        assert!((got - want).abs() < tol, "got {got}, want {want} (±{tol})");
    }
}

#[test]
fn pixel_to_data_inverts_data_to_pixel() {
    let (_, layout) = draw_svg(640, 480, |a| draw_aid_map(a, &aid_map_example()));
    let layout = layout.unwrap();
    assert!(!layout.is_empty());
    for &(inc, ant) in &[(20.0, 0.0), (35.5, 12.25), (42.0, 28.8), (59.0, 39.0), (30.0, 25.0)] {
        let (px, py) = layout.data_to_pixel(inc, ant);
        let (x, y) = layout.pixel_to_data(px, py).expect("inside");
        assert!((x - inc).abs() < 1e-9 && (y - ant).abs() < 1e-9, "{inc},{ant} -> {x},{y}");
    }
    // Whole pixels (what a click gives) land within one pixel's worth of data.
    let (px, py) = layout.data_to_pixel(42.0, 28.8);
    let (x, y) = layout.pixel_to_data(px.round(), py.round()).unwrap();
    assert!((x - 42.0).abs() < 0.2 && (y - 28.8).abs() < 0.2);
    assert_eq!(layout.pixel_to_data(layout.left_px as f64 - 5.0, py), None);
    assert_eq!(layout.pixel_to_data(px, layout.bottom_px as f64 + 1.0), None);
    assert_eq!(layout.pixel_to_data(f64::NAN, py), None);
    // Time series layout: x in % motion.
    let (_, ts) = draw_svg(640, 360, |a| draw_time_series(a, &time_series_example()));
    let ts = ts.unwrap();
    assert_eq!(ts.x_range, (0.0, 100.0));
    let (px, py) = ts.data_to_pixel(40.0, 12.0);
    let (x, y) = ts.pixel_to_data(px, py).unwrap();
    assert!((x - 40.0).abs() < 1e-9 && (y - 12.0).abs() < 1e-9);
}

#[test]
fn stick_figure_has_equal_aspect_ground_chair_and_pelvis() {
    let (svg, layout) = draw_svg(480, 480, |a| draw_stick_figure(a, &stick_figure_example(false)));
    save("stick_figure.svg", &svg);
    let layout = layout.unwrap();
    let mx = (layout.x_range.1 - layout.x_range.0) / (layout.right_px - layout.left_px) as f64;
    let my = (layout.y_range.1 - layout.y_range.0) / (layout.bottom_px - layout.top_px) as f64;
    assert!((mx / my - 1.0).abs() < 1e-9, "metres per pixel {mx} vs {my}");
    for text in ["ground", "chair", "pelvis", "body", "anterior (m)", "superior (m)"] {
        assert!(svg.contains(text), "missing `{text}`");
    }
    assert!(!svg.contains("CRITICAL"));
    assert!(svg.contains("#E69F00"), "orange pelvis");
    assert!(svg.contains("#0072B2"), "blue body");
    assert_eq!(count(&svg, "<circle"), 9, "one joint dot per point");

    let critical = checked(render_svg_stick_figure(&stick_figure_example(true), 480, 480).unwrap());
    save("stick_figure_critical.svg", &critical);
    assert!(critical.contains("CRITICAL INSTANT") && critical.contains("body (critical instant)"));
    assert!(critical.contains("#D55E00") && !critical.contains("#0072B2"), "body turns vermillion");
    // Wide canvas: still equal aspect.
    let (_, wide) = draw_svg(900, 300, |a| draw_stick_figure(a, &stick_figure_example(false)));
    let wide = wide.unwrap();
    let mx = (wide.x_range.1 - wide.x_range.0) / (wide.right_px - wide.left_px) as f64;
    let my = (wide.y_range.1 - wide.y_range.0) / (wide.bottom_px - wide.top_px) as f64;
    assert!((mx / my - 1.0).abs() < 1e-9);
}

#[test]
fn non_finite_input_names_series_and_index() {
    let mut ts = time_series_example();
    ts.series[1].values_deg[7] = f64::NAN;
    let e = render_svg_time_series(&ts, 300, 200).unwrap_err();
    assert!(
        matches!(&e, PlotError::NonFiniteValue { series, coordinate: "y", index: 7, value } if series == "current patient" && value.is_nan()),
        "{e:?}"
    );
    assert!(e.to_string().contains("`current patient`") && e.to_string().contains("y[7]"), "{e}");

    let mut ts = time_series_example();
    ts.series[0].percent_motion[3] = f64::INFINITY;
    assert!(render_svg_time_series(&ts, 300, 200)
        .unwrap_err()
        .to_string()
        .contains("`normal spine (reference)`: x[3] is inf"));
    let mut ts = time_series_example();
    ts.cursor_percent = Some(f64::NAN);
    assert!(render_svg_time_series(&ts, 300, 200).unwrap_err().to_string().contains("cursor_percent"));
    let mut ts = time_series_example();
    ts.series[0].values_deg.pop();
    assert_eq!(
        render_svg_time_series(&ts, 300, 200).unwrap_err(),
        PlotError::LengthMismatch { series: "normal spine (reference)".into(), expected: 51, got: 50 }
    );

    let mut mr = moment_rotation_example();
    mr.curves[0].extension_moment_nm[4] = f64::NAN;
    let e = render_svg_moment_rotation(&mr, 300, 200).unwrap_err().to_string();
    assert!(e.contains("`normal (stiffness 1.0) extension`: y[4]"), "{e}");

    let mut map = aid_map_example();
    map.min_aid_deg[41 * 3 + 5] = f64::NEG_INFINITY;
    let e = render_svg_aid_map(&map, 300, 200).unwrap_err().to_string();
    assert!(e.contains("`min_aid_deg`: value[128]"), "{e}");
    let mut map = aid_map_example();
    map.optimum = Some(CupOrientation { inclination_deg: 40.0, anteversion_deg: f64::NAN });
    assert!(render_svg_aid_map(&map, 300, 200).unwrap_err().to_string().contains("`optimum`"));
    let mut map = aid_map_example();
    map.anteversion_deg[10] = 3.0;
    assert!(render_svg_aid_map(&map, 300, 200).unwrap_err().to_string().contains("anteversion_deg[10]"));

    let mut fig = stick_figure_example(false);
    fig.points[2].y_m = f64::NAN;
    let e = render_svg_stick_figure(&fig, 300, 200).unwrap_err().to_string();
    assert!(e.contains("`knee`: y[2]"), "{e}");
    let mut fig = stick_figure_example(false);
    fig.bones[1].to = "elbow".into();
    let e = render_svg_stick_figure(&fig, 300, 200).unwrap_err().to_string();
    assert!(e.contains("bones[1].to") && e.contains("elbow"), "{e}");
}

#[test]
fn empty_and_constant_inputs_draw_without_panicking() {
    let empty_ts = TimeSeriesPlot::default();
    assert!(checked(render_svg_time_series(&empty_ts, 400, 300).unwrap()).contains("no data"));
    let mut constant = time_series_example();
    for s in &mut constant.series {
        s.values_deg.iter_mut().for_each(|v| *v = 12.0);
    }
    constant.highlight = None;
    let (_, layout) = draw_svg(400, 300, |a| draw_time_series(a, &constant));
    let layout = layout.unwrap();
    assert!(layout.y_range.0 < 12.0 && layout.y_range.1 > 12.0);
    let mut one_point = time_series_example();
    for s in &mut one_point.series {
        s.percent_motion.truncate(1);
        s.values_deg.truncate(1);
    }
    checked(render_svg_time_series(&one_point, 400, 300).unwrap());

    checked(
        render_svg_moment_rotation(
            &MomentRotationPlot {
                curves: vec![],
                experimental_ranges: vec![],
                model_values: vec![],
                title: String::new(),
            },
            400,
            300,
        )
        .unwrap(),
    );
    checked(render_svg_moment_rotation(&MomentRotationPlot::default(), 400, 300).unwrap());

    assert!(checked(render_svg_aid_map(&AidMapPlot::default(), 400, 300).unwrap()).contains("no data"));
    let flat = AidMapPlot {
        inclination_deg: vec![40.0],
        anteversion_deg: vec![20.0],
        min_aid_deg: vec![0.0],
        show_lewinnek: false,
        ..AidMapPlot::default()
    };
    checked(render_svg_aid_map(&flat, 400, 300).unwrap());
    let mut uniform = aid_map_example();
    uniform.min_aid_deg.iter_mut().for_each(|v| *v = 5.0);
    checked(render_svg_aid_map(&uniform, 400, 300).unwrap());

    assert!(checked(render_svg_stick_figure(&StickFigurePlot::default(), 400, 300).unwrap()).contains("no data"));
    let single = StickFigurePlot {
        points: vec![BodyPoint { name: "hip".into(), x_m: 0.0, y_m: 0.0 }],
        ..StickFigurePlot::default()
    };
    checked(render_svg_stick_figure(&single, 400, 300).unwrap());
}

#[test]
fn tiny_canvases_draw_without_panicking() {
    for &(w, h) in &[(1, 1), (10, 10), (59, 400), (400, 59), (60, 60), (80, 70), (120, 90), (299, 120)] {
        let (_, l) = draw_svg(w, h, |a| draw_time_series(a, &aid_time_series_example()));
        let l = l.unwrap();
        assert!(l.is_empty() == (w < MIN_VIEW_SIZE_PX || h < MIN_VIEW_SIZE_PX), "{w}x{h}: {l:?}");
        draw_svg(w, h, |a| draw_moment_rotation(a, &moment_rotation_example())).1.unwrap();
        draw_svg(w, h, |a| draw_aid_map(a, &aid_map_example())).1.unwrap();
        draw_svg(w, h, |a| draw_stick_figure(a, &stick_figure_example(true))).1.unwrap();
    }
    save("time_series_compact_280x180.svg", &draw_svg(280, 180, |a| draw_time_series(a, &aid_time_series_example())).0);
    save("aid_map_compact_280x180.svg", &draw_svg(280, 180, |a| draw_aid_map(a, &aid_map_example())).0);
    let (_, l) = draw_svg(10, 10, |a| draw_aid_map(a, &aid_map_example()));
    assert_eq!(l.unwrap().pixel_to_data(5.0, 5.0), None);
}

#[test]
fn plot_data_round_trips_through_json() {
    // serde_json may change the last bit of a float, so compare numbers to 1e-12.
    let close = |a: &[f64], b: &[f64]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
    let map = aid_map_example();
    let back: AidMapPlot = serde_json::from_str(&serde_json::to_string(&map).unwrap()).unwrap();
    assert!(close(&back.min_aid_deg, &map.min_aid_deg) && close(&back.inclination_deg, &map.inclination_deg));
    assert_eq!((back.optimum, back.manual, back.show_lewinnek), (map.optimum, map.manual, map.show_lewinnek));
    let ts = aid_time_series_example();
    let back: TimeSeriesPlot = serde_json::from_str(&serde_json::to_string(&ts).unwrap()).unwrap();
    assert_eq!((back.band, back.series.len(), back.series[1].line), (ts.band, 2, LineKind::Dashed));
    assert!(close(&back.series[0].values_deg, &ts.series[0].values_deg));
}

#[test]
fn the_time_series_legend_takes_the_corner_the_curves_leave_free() {
    let p: Vec<f64> = (0..=100).map(f64::from).collect();
    let series = |values: Vec<f64>| TimeSeries {
        name: "pelvic tilt".into(),
        percent_motion: p.clone(),
        values_deg: values,
        line: LineKind::Solid,
        colour: None,
    };
    let plot = |values: Vec<f64>| TimeSeriesPlot { series: vec![series(values)], ..TimeSeriesPlot::default() };
    let ranges = ((0.0, 100.0), (0.0, 40.0));
    // a motion curve starting high (sitting) and falling: the upper left is taken
    let falling = plot(p.iter().map(|x| 40.0 - 0.4 * x).collect());
    assert_eq!(legend_placement(&falling, ranges.0, ranges.1, 0.4, 0.35).0, Corner::UpperRight);
    // rising: the upper right is taken, the upper left is free
    let rising = plot(p.iter().map(|x| 0.4 * x).collect());
    assert_eq!(legend_placement(&rising, ranges.0, ranges.1, 0.4, 0.35).0, Corner::UpperLeft);
    // a hump across the whole top: a lower corner
    let hump = plot(p.iter().map(|x| 39.0 - 0.0005 * (x - 50.0).powi(2)).collect());
    assert_eq!(legend_placement(&hump, ranges.0, ranges.1, 0.4, 0.35).0, Corner::LowerRight);
}

#[test]
fn the_legend_avoids_the_marker_and_makes_room_above_curves_that_fill_every_corner() {
    let p: Vec<f64> = (0..=100).map(f64::from).collect();
    let curve = |f: &dyn Fn(f64) -> f64| TimeSeries {
        name: "θ_AID".into(),
        percent_motion: p.clone(),
        values_deg: p.iter().map(|x| f(*x)).collect(),
        line: LineKind::Solid,
        colour: None,
    };
    let ranges = ((0.0, 100.0), (0.0, 40.0));
    // rising: the upper left is free, but the critical marker sits there
    let mut marked = TimeSeriesPlot { series: vec![curve(&|x| 0.4 * x)], ..TimeSeriesPlot::default() };
    marked.highlight = Some(HighlightMarker { percent_motion: 5.0, value_deg: 38.0, label: "critical".into() });
    assert_ne!(legend_placement(&marked, ranges.0, ranges.1, 0.4, 0.35).0, Corner::UpperLeft);
    // a flat curve at mid height and one crossing it: every corner holds data, so the range is
    // raised by the box (30 % of the plot) and the legend goes above the data
    let full = TimeSeriesPlot { series: vec![curve(&|x| 0.39 * x), curve(&|x| 39.0 - 0.39 * x)], ..TimeSeriesPlot::default() };
    let (corner, y) = legend_placement(&full, ranges.0, ranges.1, 0.4, 0.3);
    assert_eq!(corner, Corner::UpperRight);
    assert!((y.1 - 40.0 / 0.7).abs() < 1e-9 && y.0 == 0.0, "{y:?}");
    // the box at the raised range's top holds no data point
    assert_eq!(legend_placement(&full, ranges.0, y, 0.4, 0.3).1, y);
}
