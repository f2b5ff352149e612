#include "help.hpp"

#include "live/host/version.hpp"

namespace live::studio {

QString getting_started_html() {
  return QStringLiteral(R"(
<h2>Getting started</h2>
<p>live-studio runs <b>tasks</b>: each binds a motion generator (an MCM) to some bones of a
character, from a start to an end, with a priority (high, medium, low) and a weight. Every frame
the host gives each bone to the tasks that win it and blends them.</p>

<h3>1. Play the demo</h3>
<p>The window opens on the embedded scene with the demo tasks. Press <b>Space</b> (or Play) and
watch the <b>Timeline</b> below: one bar per task, in lanes by priority, coloured by the state
the host reports (grey WAIT, yellow START, green RUN, orange STANDBY, red KILL). The bars'
names say what they do: <i>bend-elbow-40</i>, then <i>bend-elbow-80</i> takes the right forearm
over (higher priority) while the first waits in STANDBY, and <i>twist-forearm</i> is blended with
it from 20 s; <i>wave</i> and <i>look-around</i> move other bones at the same time; the
high-priority <i>bow</i> takes the spine from <i>lean</i>.</p>

<h3>2. Give an order</h3>
<p>In <b>Orders</b>, type <i>walk to the red box</i> and press Enter. The decision unit turns
it into tasks, added in one undo step. The panel lists the orders it understands and the
scene's objects; names complete as you type. When earlier orders' tasks still run, choose
whether the new order waits for them or replaces them.</p>

<h3>3. Change a task</h3>
<p>Click a bar: the <b>Task editor</b> shows it; change a field and press Apply. Drag a bar's
ends to change its start or end, or its middle to move it (whole frames). Choose a bone in the
<b>Scene</b> tree to see only its tasks and which one won it when. <b>Ctrl+Z</b> undoes any
edit.</p>

<h3>4. Look around</h3>
<p>In the 3D view, drag with the left button to orbit, with the right or middle button to pan,
and use the wheel to zoom; <b>F</b> frames the selection, <b>S</b> shows the skeleton,
<b>B</b> switches between the body and the capsules that dynamics uses.</p>

<h3>5. Keep it</h3>
<p><b>Ctrl+S</b> saves the tasks as a task file that <code>live run --tasks</code> runs;
<b>Ctrl+E</b> exports the run as binary glTF for any viewer; Playback &gt; Record keeps bones'
motion as a clip.</p>
<p>Help &gt; Getting started shows this page again. The README and gui/README.md say more.</p>
)");
}

QString about_html() {
  return QStringLiteral(
             "<h3>live-studio %1</h3>"
             "<p>The GUI of LIVE: compose tasks, run them on a scene, and watch on the timeline "
             "how the host schedules and blends several motion generators at once, per bone.</p>"
             "<p>After &ldquo;Co-operative and concurrent blending motion generators&rdquo; "
             "(Bonnafous, Menou, Jessel, Caubet, IRIT).</p>"
             "<p>Built with Qt %2.</p>")
      .arg(QString::fromUtf8(kVersion), QString::fromUtf8(qVersion()));
}

}  // namespace live::studio
