//! The only browser-facing module: converts JavaScript values to Rust types and back, and hands
//! canvases to the backend-generic plots. No model logic lives here.

use plotters::prelude::*;
use plotters_canvas::CanvasBackend;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use crate::views;

#[wasm_bindgen(start)]
pub fn start() {
    // A panic becomes a readable message in the console/page instead of "unreachable executed".
    console_error_panic_hook::set_once();
}

fn to_js<T: serde::Serialize>(value: &T) -> Result<JsValue, JsError> {
    let ser = serde_wasm_bindgen::Serializer::json_compatible();
    value.serialize(&ser).map_err(|e| JsError::new(&format!("internal: could not convert the result: {e}")))
}

fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

fn canvas_area(canvas: HtmlCanvasElement) -> Result<DrawingArea<CanvasBackend, plotters::coord::Shift>, JsError> {
    CanvasBackend::with_canvas_object(canvas)
        .map(|b| b.into_drawing_area())
        .ok_or_else(|| JsError::new("internal: the canvas has no 2-D context"))
}

/// Draws the "Spine unit" panel on `canvas` for `stiffness_factor` (1.0 … 3.0) and returns its data
/// (`{stiffness_factor, table7: {rows: […]}, plot}`).
#[wasm_bindgen]
pub fn draw_spine_unit(canvas: HtmlCanvasElement, stiffness_factor: f64) -> Result<JsValue, JsError> {
    let view = views::spine_unit(stiffness_factor).map_err(err)?;
    let area = canvas_area(canvas)?;
    crate::plot::draw_moment_rotation(&area, &view.plot).map_err(err)?;
    area.present().map_err(err)?;
    to_js(&view)
}

/// The input schema (`InputSchema` as JSON): every input's name, path, section, flag, unit,
/// range, default, step, label and help; the presets and the reference constants. The page
/// builds its controls from it at start-up.
#[wasm_bindgen]
pub fn input_schema() -> Result<JsValue, JsError> {
    to_js(&crate::planner::schema::InputSchema::current())
}

fn from_js<T: serde::de::DeserializeOwned>(value: JsValue, what: &str) -> Result<T, JsError> {
    serde_wasm_bindgen::from_value(value).map_err(|e| JsError::new(&format!("`{what}`: {e}")))
}

/// Draws a time-series plot (`TimeSeriesPlot` as JSON) on `canvas`.
#[wasm_bindgen]
pub fn draw_time_series(canvas: HtmlCanvasElement, plot: JsValue) -> Result<JsValue, JsError> {
    let plot: crate::plot::TimeSeriesPlot = from_js(plot, "plot")?;
    let area = canvas_area(canvas)?;
    let layout = crate::plot::draw_time_series(&area, &plot).map_err(err)?;
    area.present().map_err(err)?;
    to_js(&layout)
}

/// Draws the minimum-AID map (`AidMapPlot` as JSON); returns its layout for click mapping.
#[wasm_bindgen]
pub fn draw_aid_map(canvas: HtmlCanvasElement, plot: JsValue) -> Result<JsValue, JsError> {
    let plot: crate::plot::AidMapPlot = from_js(plot, "plot")?;
    let area = canvas_area(canvas)?;
    let layout = crate::plot::draw_aid_map(&area, &plot).map_err(err)?;
    area.present().map_err(err)?;
    to_js(&layout)
}

/// Turns a click on the map (canvas pixels) into `{inclination_deg, anteversion_deg}`, or `null`
/// outside the plotting area.
#[wasm_bindgen]
pub fn map_pixel_to_orientation(layout: JsValue, px: f64, py: f64) -> Result<JsValue, JsError> {
    let layout: crate::plot::PlotLayout = from_js(layout, "layout")?;
    match layout.pixel_to_data(px, py) {
        Some((inc, ant)) => to_js(&crate::plot::CupOrientation { inclination_deg: inc, anteversion_deg: ant }),
        None => Ok(JsValue::NULL),
    }
}

/// Draws the stick figure (`StickFigurePlot` as JSON).
#[wasm_bindgen]
pub fn draw_stick_figure(canvas: HtmlCanvasElement, plot: JsValue) -> Result<(), JsError> {
    let plot: crate::plot::StickFigurePlot = from_js(plot, "plot")?;
    let area = canvas_area(canvas)?;
    crate::plot::draw_stick_figure(&area, &plot).map_err(err)?;
    area.present().map_err(err)
}

/// Draws the standing and seated radiograph postures (`RadiographFramesPlot` as JSON).
#[wasm_bindgen]
pub fn draw_radiograph_frames(canvas: HtmlCanvasElement, plot: JsValue) -> Result<(), JsError> {
    let plot: crate::plot::RadiographFramesPlot = from_js(plot, "plot")?;
    let area = canvas_area(canvas)?;
    crate::plot::draw_radiograph_frames(&area, &plot).map_err(err)?;
    area.present().map_err(err)
}

/// The solver's progress callback for a page's `progress` function: called with the iteration
/// count every fifth iteration (the page shows it while a solve runs).
fn progress_sink(progress: Option<js_sys::Function>) -> Option<Box<dyn FnMut(usize)>> {
    progress.map(|f| {
        Box::new(move |iteration: usize| {
            if iteration % 5 == 0 {
                let _ = f.call1(&JsValue::NULL, &JsValue::from_f64(iteration as f64));
            }
        }) as Box<dyn FnMut(usize)>
    })
}

fn now_ms() -> f64 {
    // `performance.now()` on the page and in a worker; `Date.now()` if neither exposes it.
    let global = js_sys::global();
    js_sys::Reflect::get(&global, &JsValue::from_str("performance"))
        .ok()
        .and_then(|p| {
            let f = js_sys::Reflect::get(&p, &JsValue::from_str("now")).ok()?;
            let f: js_sys::Function = f.dyn_into().ok()?;
            f.call0(&p).ok()?.as_f64()
        })
        .unwrap_or_else(js_sys::Date::now)
}

/// A planning session for the page's worker: keeps the last solution for warm starts.
#[wasm_bindgen]
pub struct Planner {
    session: crate::planner::PlannerSession,
    /// The last plan's conversion of its view to a JS value (ms).
    to_js_ms: f64,
}

#[wasm_bindgen]
impl Planner {
    #[wasm_bindgen(constructor)]
    pub fn new() -> Planner {
        Planner { session: crate::planner::PlannerSession::new(), to_js_ms: 0.0 }
    }

    /// Forgets the last solution and the normal reference: the next plan is a cold solve, the
    /// same as the CLI's (the page's "Re-solve cold").
    pub fn reset(&mut self) {
        self.session = crate::planner::PlannerSession::new();
    }

    /// Plans one request (`PlanRequest` as JSON) and returns the `PlanView`. Errors are thrown
    /// as "`field`: message". `progress` is called with iteration counts when available.
    pub fn plan(&mut self, request: JsValue, progress: Option<js_sys::Function>) -> Result<JsValue, JsError> {
        let request: crate::planner::PlanRequest = from_js(request, "request")?;
        self.session.set_progress(progress_sink(progress));
        let view = self.session.plan(&request, &now_ms);
        self.session.set_progress(None);
        let t = now_ms();
        let out = to_js(&view.map_err(err)?);
        self.to_js_ms = now_ms() - t;
        out
    }

    /// Warm-start each new normal-spine reference from the last one (the default) or solve it
    /// cold, as before (`false`; the page benchmark's side-by-side).
    pub fn set_warm_reference(&mut self, warm: bool) {
        self.session.set_warm_reference(warm);
    }

    /// Where the last plan's time went (`PlanTimings` and `to_js_ms`, milliseconds): the page's
    /// latency benchmark prints it.
    pub fn last_timings(&self) -> Result<JsValue, JsError> {
        #[derive(serde::Serialize)]
        struct Out<'a> {
            #[serde(flatten)]
            session: &'a crate::planner::session::PlanTimings,
            to_js_ms: f64,
        }
        to_js(&Out { session: self.session.last_timings(), to_js_ms: self.to_js_ms })
    }
}

#[wasm_bindgen]
impl Planner {
    /// The placement-error view (`PlacementView`) for the last planned motion: `request` is the
    /// `PlanRequest` just planned (its implant, manual cup and inclination range), `placement` a
    /// `PlacementRequest`, `map` the plan's `AidMapPlot`. Errors are thrown as "`field`: message".
    pub fn placement(&self, request: JsValue, placement: JsValue, map: JsValue) -> Result<JsValue, JsError> {
        let request: crate::planner::PlanRequest = from_js(request, "request")?;
        let placement: crate::implant::PlacementRequest = from_js(placement, "placement")?;
        let map: crate::plot::AidMapPlot = from_js(map, "map")?;
        crate::planner::schema::InputSchema::current().placement.check(&placement).map_err(err)?;
        placement.validate().map_err(err)?;
        let motion = self.session.last_motion().ok_or_else(|| JsError::new("`placement`: plan a motion first"))?;
        let implant = request.cup.implant.to_implant().map_err(err)?;
        let view = crate::placement_view::placement_view(
            &implant,
            &motion,
            &request.cup.optimiser_settings(),
            &request.cup.manual_cup(),
            &map,
            &placement,
        )
        .map_err(err)?;
        to_js(&view)
    }
}

/// One activity's solver for a page worker (one worker per chosen activity, each with its own
/// warm start): `new ActivityPlanner("pick-up")`.
#[wasm_bindgen]
pub struct ActivityPlanner {
    session: crate::activity::view::ActivitySession,
}

#[wasm_bindgen]
impl ActivityPlanner {
    /// The planner of the activity called `name` (an error names the accepted names).
    #[wasm_bindgen(constructor)]
    pub fn new(name: &str) -> Result<ActivityPlanner, JsError> {
        let activity = crate::activity::Activity::parse("activity", name).map_err(err)?;
        Ok(ActivityPlanner { session: crate::activity::view::ActivitySession::new(activity) })
    }

    /// Forgets the warm start (the next plan is a cold solve, as the CLI's).
    pub fn reset(&mut self) {
        self.session.reset();
    }

    /// Solves this activity for `request` (a `PlanRequest`) and returns its `ActivityView`.
    pub fn plan(&mut self, request: JsValue, progress: Option<js_sys::Function>) -> Result<JsValue, JsError> {
        let request: crate::planner::PlanRequest = from_js(request, "request")?;
        self.session.set_progress(progress_sink(progress));
        to_js(&self.session.plan(&request, &now_ms).map_err(err)?)
    }
}

/// The cup for the union of the chosen activities (`UnionView`): `request` a `PlanRequest` (its
/// `cup`), `motions` a list of `{activity, time_s, hip_flexion_deg, pelvic_tilt_deg, status,
/// peak_hip_flexion_deg}` (an `ActivityView` or the sit-to-stand's `SimulationView` with its
/// activity named). Eq. (11) over the union runs in the core (`activity::view::union_view`).
#[wasm_bindgen]
pub fn activity_union(request: JsValue, motions: JsValue) -> Result<JsValue, JsError> {
    let request: crate::planner::PlanRequest = from_js(request, "request")?;
    let motions: Vec<crate::activity::view::MotionOfActivity> = from_js(motions, "motions")?;
    to_js(&crate::activity::view::union_view(&request.cup, &motions).map_err(err)?)
}

impl Default for Planner {
    fn default() -> Self {
        Self::new()
    }
}

/// The shared benchmark set (`hipspine bench`: the paper mesh's rows and the planner's
/// default mesh's beside them) timed in this browser: `{name: median_ms}`.
#[wasm_bindgen]
pub fn run_benchmarks() -> Result<JsValue, JsError> {
    let timings = crate::bench::run_with_meshes(&now_ms, true, &[crate::planner::schema_mesh::PLANNER_MESH]);
    let map: std::collections::BTreeMap<String, f64> = timings.into_iter().map(|t| (t.name, t.median_ms)).collect();
    to_js(&map)
}

#[cfg(feature = "test-exports")]
#[wasm_bindgen]
impl Planner {
    /// Panics on purpose: the page tests use it to check that a panic becomes a readable error
    /// and that the page recovers. Only in a build with the `test-exports` feature (the page
    /// tests'); the page's own build has no such export.
    pub fn debug_panic(&self) {
        panic!("deliberate panic requested by a test (Planner::debug_panic)");
    }
}

/// The whole Table 10 on the default mesh, solved in this wasm instance (its rows, as
/// `hipspine table10 --json` prints them): the page tests compare it with the native CLI's.
/// Only in a build with the `test-exports` feature.
#[cfg(feature = "test-exports")]
#[wasm_bindgen]
pub fn table10_rows() -> Result<JsValue, JsError> {
    let t = crate::table10::reproduce(&crate::sts::StsSettings::default(), &crate::implant::Implant::default(), None).map_err(err)?;
    to_js(&t.rows)
}

/// The placement analysis' reproducibility probe (`implant::risk::reproducibility_probe`) computed
/// in this wasm instance, one `name hexbits` line per number, as tests/data/placement_bits.txt
/// holds the native ones. Only in a build with the `test-exports` feature.
#[cfg(feature = "test-exports")]
#[wasm_bindgen]
pub fn placement_probe() -> Result<String, JsError> {
    let probe = crate::implant::risk::reproducibility_probe().map_err(err)?;
    Ok(probe.iter().map(|(k, v)| format!("{k} {:016x}\n", v.to_bits())).collect())
}
