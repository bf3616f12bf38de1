//! The changes of one `<link>`: its inertial, then its visuals and collisions.

use super::fields::Fields;
use super::{Change, Ctx, inertia, items};

/// The changes of link `o` (old) against link `n` (new).
pub(in crate::diff) fn link(ctx: &Ctx<'_>, o: usize, n: usize) -> Vec<Change> {
    let (od, nd) = (&ctx.old.file.doc, &ctx.new.file.doc);
    let mut f = Fields::new(od.link(o), nd.link(n), String::new());
    inertia::inertial(&mut f, &od.robot.links[o], &nd.robot.links[n]);
    let mut out = f.out;
    for kind in ["visual", "collision"] {
        items::items(ctx, o, n, kind, &mut out);
    }
    out
}
