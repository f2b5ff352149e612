// What live-studio says about itself: the Getting started page (Help > Getting started, shown by
// itself on the first run) and the About box's text.
#ifndef LIVE_STUDIO_HELP_HPP
#define LIVE_STUDIO_HELP_HPP

#include <QString>

namespace live::studio {

// A short page, as HTML: what the window shows, what to try first, where the rest is.
QString getting_started_html();

// The program, its version, what it does, the paper it follows, and where to read more.
QString about_html();

}  // namespace live::studio

#endif  // LIVE_STUDIO_HELP_HPP
