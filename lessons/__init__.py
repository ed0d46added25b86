"""The shipped lessons: installed as the package `lightlab.lessons_data` (see pyproject.toml's
package-dir), found with importlib.resources (lightlab.lessons.folders). Data only: this
file just makes the folder a package; the lessons are the *.toml files beside it."""
