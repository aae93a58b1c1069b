//! `pm_render::plot::line_chart`: a chart of a measured series with error bars against a
//! reference line is a valid PNG of the size asked for, with both series' colours drawn;
//! logarithmic axes work; points a log axis cannot show are refused.

use pm_render::Picture;
use pm_render::picture::PALETTE;
use pm_render::plot::{Chart, PlotError, Series, SeriesStyle, chart_picture, line_chart};

fn series() -> Vec<Series> {
    let measured = (1..=6)
        .map(|i| {
            let x = f64::from(i);
            (x, 2.0 * x + 0.1 * (-1f64).powi(i), 0.3)
        })
        .collect();
    let exact = (1..=6)
        .map(|i| (f64::from(i), 2.0 * f64::from(i), 0.0))
        .collect();
    vec![
        Series::new("measured", SeriesStyle::Points, measured),
        Series::new("p = 2 rho", SeriesStyle::Line, exact),
    ]
}

fn count(p: &Picture, colour: [u8; 3]) -> usize {
    p.rgb.chunks_exact(3).filter(|c| *c == colour).count()
}

#[test]
fn a_chart_is_a_png_of_the_size_asked_for() {
    let dir = std::env::temp_dir().join(format!("pm-render-plot-{}", std::process::id()));
    let path = dir.join("eos.png");
    let mut chart = Chart::new("equation of state", "rho", "p");
    chart.width = 640;
    chart.height = 480;
    line_chart(&path, &chart, &series()).unwrap();

    let p = Picture::read_png(&path).unwrap();
    assert_eq!((p.width, p.height), (640, 480));
    assert_eq!(
        p,
        chart_picture(&chart, &series()).unwrap(),
        "the file is the picture"
    );
    // Six markers of radius 7 and their bars in the first colour; a 2-pixel line in the second.
    assert!(
        count(&p, PALETTE[0]) > 6 * 50,
        "markers: {}",
        count(&p, PALETTE[0])
    );
    assert!(
        count(&p, PALETTE[1]) > 300,
        "line: {}",
        count(&p, PALETTE[1])
    );
}

#[test]
fn log_axes_draw_and_refuse_what_they_cannot_show() {
    let mut chart = Chart::new("accuracy", "dt", "error");
    chart.log_x = true;
    chart.log_y = true;
    // Error bars reaching below zero are cut at the axis, not refused.
    let s = vec![Series::new(
        "error",
        SeriesStyle::LinePoints,
        vec![(0.01, 1e-4, 2e-4), (0.02, 4e-4, 1e-4), (0.04, 1.6e-3, 1e-4)],
    )];
    let p = chart_picture(&chart, &s).unwrap();
    let dir = std::env::temp_dir().join(format!("pm-render-plot-{}", std::process::id()));
    line_chart(&dir.join("log.png"), &chart, &s).unwrap();
    assert_eq!((p.width, p.height), (800, 600));
    assert!(count(&p, PALETTE[0]) > 100);

    let bad = vec![Series::new(
        "error",
        SeriesStyle::Points,
        vec![(0.01, 0.0, 0.0)],
    )];
    match chart_picture(&chart, &bad) {
        Err(PlotError::NotPositive { axis, value, .. }) => assert_eq!((axis, value), ("y", 0.0)),
        other => panic!("expected NotPositive, got {other:?}"),
    }
    let nan = vec![Series::new(
        "x",
        SeriesStyle::Points,
        vec![(1.0, f64::NAN, 0.0)],
    )];
    assert!(matches!(
        chart_picture(&Chart::new("", "", ""), &nan),
        Err(PlotError::BadPoint { index: 0, .. })
    ));
    assert!(matches!(
        chart_picture(&Chart::new("empty", "", ""), &[]),
        Err(PlotError::NoPoints { .. })
    ));
}
