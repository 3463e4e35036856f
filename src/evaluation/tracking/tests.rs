use super::*;
use crate::channel::Dof;

/// The row layout read three independent ways — the channel list's paths and units, the
/// index functions, and the values a known signal puts there — for two orders and two
/// channels (a one-order, one-channel tracker cannot tell `o · width` from `o / width`):
/// at a constant 10 Hz, `a = 2 cos 3Φ + 0.5` and `b = −sin Φ = cos(Φ + 90°)`. The
/// signals are exactly in the fitted basis, so the fit is exact up to round-off: 200
/// steps per window of terms ≤ 2.5 with a well-conditioned Gram (orthogonal functions over
/// whole revolutions) give ≲ 1e−12; 1e−10 is far below the O(1) a misplaced value makes.
#[test]
fn row_layout_indices_and_names_agree_with_a_known_signal() {
    // two channels with ids (the index functions look channels up by id)
    let (id_a, id_b) = (
        ChannelId::body(Quantity::Displacement, Dof::X),
        ChannelId::foundation_force(Dof::Z),
    );
    let with_id = |mut c: Channel, id| {
        c.id = Some(id);
        c
    };
    let ch = vec![
        with_id(Channel::nested("a", "m", "signal a"), id_a),
        with_id(Channel::nested("b", "N", "signal b"), id_b),
    ];
    let mut tr = OrderTracker::new(ch.clone(), vec![vec![(0, 1.0)], vec![(1, 1.0)]], &[1, 3], 2);
    assert_eq!(tr.orders(), &[1, 3]);
    assert_eq!(tr.tracked(), ch.as_slice());
    let names = tr.channels();
    let paths: Vec<&str> = names.iter().map(|c| c.path.as_str()).collect();
    let mut want = Vec::new();
    for k in [1, 3] {
        want.push(format!("tracking/order{k}/time"));
        want.push(format!("tracking/order{k}/speed_hz"));
        for c in ["a", "b"] {
            want.push(format!("tracking/order{k}/{c}/amplitude"));
            want.push(format!("tracking/order{k}/{c}/phase_deg"));
        }
    }
    assert_eq!(paths, want);
    let units: Vec<&str> = names.iter().map(|c| c.units.as_str()).collect();
    assert_eq!(units[..6], ["s", "Hz", "m", "deg", "N", "deg"]);
    assert_eq!(units[..6], units[6..]);
    assert_eq!(tr.time_index(1), Some(0));
    assert_eq!(tr.time_index(3), Some(6));
    assert_eq!(tr.time_index(2), None);
    assert_eq!(tr.amplitude_index(1, "a"), Some(2));
    assert_eq!(tr.amplitude_index(1, "b"), Some(4));
    assert_eq!(tr.amplitude_index(3, "a"), Some(8));
    assert_eq!(tr.amplitude_index(3, "b"), Some(10));
    assert_eq!(tr.amplitude_index(2, "a"), None);
    assert_eq!(tr.amplitude_index(1, "c"), None);
    // the same by id
    assert_eq!(tr.amplitude_index_of(1, id_a), Some(2));
    assert_eq!(tr.amplitude_index_of(1, id_b), Some(4));
    assert_eq!(tr.amplitude_index_of(3, id_a), Some(8));
    assert_eq!(tr.amplitude_index_of(3, id_b), Some(10));
    assert_eq!(tr.amplitude_index_of(2, id_a), None);
    assert_eq!(
        tr.amplitude_index_of(1, ChannelId::foundation_force(Dof::X)),
        None
    );
    // the tracking channels carry the tracked ids
    assert_eq!(names[2].id, Some(id_a.tracked(1).amplitude()));
    assert_eq!(names[11].id, Some(id_b.tracked(3).phase()));
    assert_eq!(names[6].id, Some(ChannelId::TIME.tracked(3)));

    // 1 s at 10 Hz, 100 steps a revolution: revolutions 0..=9 seen, 0..=8 complete, a
    // window of 2 at each completion from the second: 8 windows
    let (h, f) = (1e-3, 10.0);
    let mut rows = Vec::new();
    for n in 0..1000 {
        let t = n as f64 * h;
        let phi = 2.0 * PI * f * t;
        let y = [2.0 * (3.0 * phi).cos() + 0.5, -phi.sin()];
        if let Some(r) = tr.step(t, f, phi, &y) {
            rows.push(r.to_vec());
        }
    }
    assert_eq!(rows.len(), 8);
    assert_eq!(tr.windows(), 8);
    let r = rows.last().expect("a window");
    // the last window holds revolutions 7 and 8: steps 700..=899 (a boundary step that
    // round-off puts in the neighbouring revolution moves the mean by h/200)
    for i in [0, 6] {
        assert!((r[i] - 0.7995).abs() < 1e-5, "window time {}", r[i]);
        assert!((r[i + 1] - f).abs() < 1e-12, "window speed {}", r[i + 1]);
    }
    let near = |i: usize, v: f64| assert!((r[i] - v).abs() < 1e-10, "row[{i}] = {}, not {v}", r[i]);
    near(2, 0.0); // order 1 of a
    near(4, 1.0); // order 1 of b, at +90°
    near(5, 90.0);
    near(8, 2.0); // order 3 of a, at 0°
    near(9, 0.0);
    near(10, 0.0); // order 3 of b
}
