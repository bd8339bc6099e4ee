# `make figures`: thesis chapter 8 again.  Rebuilds the example models
# with dmm-mkmuscle, runs every experiment into $(BUILD)/figures, draws
# docs/figures/*.svg and rewrites the generated tables of
# docs/validation.md (tools/validation.sh says how).
.PHONY: figures
figures: $(BUILD)/dmm $(BUILD)/dmm-mkmuscle
	@tools/validation.sh $(BUILD)
