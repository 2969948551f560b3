# Sources of the priority stage.
