"""The docks and their dialogs: files, relations, objects, issues, robot pose, the relation
matrix, camera calibration, dataset statistics."""
