blocks:
	drive: {type: Constant}
