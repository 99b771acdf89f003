"""libibl's FreeCAD workbench: the model in the active 3D view, lit from a light probe (or the
built-in sky) by libibl's render job, in seconds. `scene` turns a document into an ibl.Scene,
`camera` a view's camera into an ibl.Camera, `preferences` keeps the settings in FreeCAD's
parameter store, `render_view` is the Render view command. Only `render_view` needs the GUI."""
